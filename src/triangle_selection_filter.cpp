/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include <pcl/surface/triangle_selection_filter.h>
#include <pcl/surface/triangle_selection_record.h>
#include <pcl/conversions.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

void
pcl::TriangleSelectionFilter::performProcessing (pcl::PolygonMesh& output)
{
  duplicates_removed_ = overlaps_skipped_ = invalid_removed_ = 0;
  const pcl::PolygonMesh& input = *input_mesh_;
  output.header = input.header;
  output.cloud = input.cloud;
  output.polygons.clear ();
  output.polygons.reserve (input.polygons.size ());

  pcl::PointCloud<pcl::PointXYZ> positions;
  pcl::fromPCLPointCloud2 (input.cloud, positions);
  const std::size_t num_vertices = positions.size ();

  TriangleSelectionRecord record;
  record.reserve (num_vertices, input.polygons.size ());
  for (const pcl::Vertices& polygon : input.polygons)
  {
    const auto& v = polygon.vertices;
    if (v.size () != 3)
    {
      output.polygons.push_back (polygon);
      continue;
    }
    if (std::any_of (v.begin (), v.end (), [&] (index_t i) { return (i < 0 || static_cast<std::size_t> (i) >= num_vertices); }))
    {
      ++invalid_removed_;
      continue;
    }
    const auto outcome = record.insert (v[0], v[1], v[2], positions, skip_overlaps_);
    switch (outcome)
    {
      case TriangleSelectionRecord::Outcome::inserted: output.polygons.push_back (polygon); break;
      case TriangleSelectionRecord::Outcome::duplicate: ++duplicates_removed_; break;
      case TriangleSelectionRecord::Outcome::overlap: ++overlaps_skipped_; break;
      case TriangleSelectionRecord::Outcome::degenerate: ++invalid_removed_; break;
    }
  }
}
