/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/console/print.h>
#include <pcl/surface/fan_mesh/cloud_positions.h>
#include <pcl/surface/triangle_selection_filter.h>
#include <pcl/surface/triangle_selection_record.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <algorithm>

void
pcl::TriangleSelectionFilter::performProcessing (pcl::PolygonMesh& output)
{
  duplicates_removed_ = overlaps_skipped_ = invalid_removed_ = 0;
  const pcl::PolygonMesh& input = *input_mesh_;
  output.header = input.header;
  output.cloud = input.cloud;
  output.polygons.clear();
  output.polygons.reserve (input.polygons.size());

  const std::size_t num_vertices =
      static_cast<std::size_t> (input.cloud.width) * input.cloud.height;
  // Positions only for the overlap test, read whatever the coordinates' type (doubles
  // too).
  pcl::PointCloud<pcl::PointXYZ> positions;
  if (skip_overlaps_)
    for (const Eigen::Vector3f& p : fan_mesh::positionsOf (input.cloud))
      positions.push_back (pcl::PointXYZ (p.x(), p.y(), p.z()));
  const bool check_overlaps = skip_overlaps_ && positions.size() == num_vertices;
  if (skip_overlaps_ && !check_overlaps)
    PCL_WARN ("[pcl::%s::performProcessing] the mesh's cloud has no usable x, y, z: "
              "overlaps are not checked.\n",
              getClassName().c_str());

  TriangleSelectionRecord record;
  record.reserve (num_vertices, input.polygons.size());
  for (const pcl::Vertices& polygon : input.polygons) {
    const auto& v = polygon.vertices;
    if (v.size() != 3) {
      output.polygons.push_back (polygon);
      continue;
    }
    if (std::any_of (v.begin(), v.end(), [&] (index_t i) {
          return (i < 0 || static_cast<std::size_t> (i) >= num_vertices);
        })) {
      ++invalid_removed_;
      continue;
    }
    const auto outcome = record.insert (v[0], v[1], v[2], positions, check_overlaps);
    switch (outcome) {
    case TriangleSelectionRecord::Outcome::inserted:
      output.polygons.push_back (polygon);
      break;
    case TriangleSelectionRecord::Outcome::duplicate:
      ++duplicates_removed_;
      break;
    case TriangleSelectionRecord::Outcome::overlap:
      ++overlaps_skipped_;
      break;
    case TriangleSelectionRecord::Outcome::degenerate:
      ++invalid_removed_;
      break;
    }
  }
}
