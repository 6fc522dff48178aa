// The project's C++ mesh metrics agree with the reference, ../shared/tools/eval_mesh.py
// (Open3D), within 1 % per metric on the horse meshed by FanMeshReconstruction and by
// PCL's GP3. Skips when
// ../shared (horse.ply, eval_mesh.py) or Debian's python3-open3d is absent.
#include <pcl/surface/fan_mesh.h>

#include <gtest/gtest.h>

#include "eval/greedy_projection.h"
#include "eval/mesh_metrics.h"
#include "fan_mesh_test_support.h"
#include "io/mesh_io.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>

using namespace fan_mesh_tools;

namespace {

const std::filesystem::path kShared = std::filesystem::path (FAN_MESH_SHARED_DATA_DIR);
const std::filesystem::path kHorse = kShared / "horse.ply";
const std::filesystem::path kEval = kShared / ".." / "tools" / "eval_mesh.py";
const char* kPython = "/usr/bin/python3";
// Accuracy mean is a mean of a heavy-tailed distance: 4 * 10^6 samples on both sides
// (eval_mesh.py's default is 2 * 10^5) keep its sampling noise well inside the 1 %
// asked.
constexpr std::size_t kSamples = 4000000;

/** The number after "key": in eval_mesh.py's one-line JSON (NaN when absent). */
double
jsonNumber (const std::string& json, const std::string& key)
{
  const std::size_t at = json.find ("\"" + key + "\":");
  return at == std::string::npos
             ? std::nan ("")
             : std::strtod (json.c_str() + at + key.size() + 3, nullptr);
}

/** |a - b| within 1 % of the larger (equal when both are 0), or within \a floor. */
void
expectWithinOnePercent (const std::string& what,
                        double cpp,
                        double reference,
                        double floor = 0.0)
{
  const double scale = std::max (std::abs (cpp), std::abs (reference));
  const double relative = scale > 0.0 ? std::abs (cpp - reference) / scale : 0.0;
  std::cout << "  " << what << ": C++ " << cpp << ", eval_mesh.py " << reference
            << ", relative difference " << 100.0 * relative << " %\n";
  if (std::abs (cpp - reference) > floor)
    EXPECT_LE (relative, 0.01) << what;
}

void
compareWithReference (const std::string& name,
                      const pcl::PolygonMesh& mesh,
                      const TriangleSoup& gt)
{
  const std::filesystem::path dir =
      std::filesystem::path (FAN_MESH_BINARY_DIR) / "test" / "eval_agreement";
  std::filesystem::create_directories (dir);
  const std::string path = (dir / (name + ".ply")).string();
  std::string error;
  ASSERT_TRUE (saveMesh (path, mesh, false, error)) << error;
  const std::string json = fan_mesh_test::commandOutput (
      std::string (kPython) + " " + kEval.string() + " " + kHorse.string() + " " +
      path + " --json --samples " + std::to_string (kSamples));
  ASSERT_FALSE (json.empty()) << "eval_mesh.py failed on " << path;
  const MeshQuality q = evaluateAgainstMesh (toTriangleSoup (mesh), gt, kSamples);
  std::cout << name << ":\n";
  expectWithinOnePercent (
      "coverage@0.05h %", q.coverage_005h_pct, jsonNumber (json, "coverage_0.05h_pct"));
  expectWithinOnePercent (
      "coverage@0.1h %", q.coverage_01h_pct, jsonNumber (json, "coverage_0.1h_pct"));
  expectWithinOnePercent (
      "coverage@0.25h %", q.coverage_025h_pct, jsonNumber (json, "coverage_0.25h_pct"));
  expectWithinOnePercent (
      "accuracy mean h",
      q.accuracy_mean_h,
      jsonNumber (json, "accuracy_mean_h"),
      // A mesh on its points has a mean distance of a few thousandths of h: there the
      // samples' noise is larger than 1 % of it.
      1e-4);
  expectWithinOnePercent ("regular %", q.regular_pct, jsonNumber (json, "regular_pct"));
  expectWithinOnePercent ("duplicates",
                          static_cast<double> (q.duplicate_triangles),
                          jsonNumber (json, "duplicate_triangles"));
  expectWithinOnePercent ("non-manifold edge %",
                          q.topology.nonmanifold_edge_pct,
                          jsonNumber (json, "nonmanifold_edge_pct"));
  expectWithinOnePercent ("spacing h", q.spacing_h, jsonNumber (json, "spacing_h"));
  const MeshTopology& t = q.topology;
  expectWithinOnePercent (
      "boundary edge %", t.boundary_edge_pct, jsonNumber (json, "boundary_edge_pct"));
  expectWithinOnePercent (
      "edges", static_cast<double> (t.edges), jsonNumber (json, "edges"));
  expectWithinOnePercent ("non-manifold vertex %",
                          t.nonmanifold_vertex_pct,
                          jsonNumber (json, "nonmanifold_vertex_pct"));
  expectWithinOnePercent ("inconsistent edge %",
                          t.inconsistent_edge_pct,
                          jsonNumber (json, "inconsistent_edge_pct"));
  expectWithinOnePercent ("components",
                          static_cast<double> (t.components),
                          jsonNumber (json, "components"));
  expectWithinOnePercent ("boundary loops",
                          static_cast<double> (t.boundary_loops),
                          jsonNumber (json, "boundary_loops"));
  expectWithinOnePercent ("area ratio", t.area_ratio, jsonNumber (json, "area_ratio"));
}

class MetricsAgainstEvalMesh : public ::testing::Test {
protected:
  void
  SetUp () override
  {
    if (!std::filesystem::exists (kHorse) || !std::filesystem::exists (kEval))
      GTEST_SKIP() << "no " << kHorse << " or " << kEval << " (../shared is absent)";
    if (std::system (
            (std::string (kPython) + " -c 'import open3d' > /dev/null 2>&1").c_str()) !=
        0)
      GTEST_SKIP() << "python3-open3d is not installed for " << kPython;
    std::string error;
    ASSERT_TRUE (loadCloud (kHorse.string(), *cloud_, error)) << error;
    ASSERT_TRUE (fan_mesh_test::readPlyMesh (kHorse.string(), gt_));
  }

  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud_{new pcl::PointCloud<pcl::PointXYZ>};
  TriangleSoup gt_;
};

} // namespace

TEST_F (MetricsAgainstEvalMesh, FanMeshOfTheHorseWithinOnePercent)
{
  pcl::FanMeshReconstruction<pcl::PointXYZ> fan_mesh;
  fan_mesh.setInputCloud (cloud_);
  pcl::PolygonMesh mesh;
  fan_mesh.reconstruct (mesh);
  ASSERT_GT (mesh.polygons.size(), 90000u);
  compareWithReference ("fan_mesh", mesh, gt_);
}

TEST_F (MetricsAgainstEvalMesh, FanSetOfTheHorseWithinOnePercent)
{
  pcl::FanMeshReconstruction<pcl::PointXYZ> fan_mesh;
  fan_mesh.setInputCloud (cloud_);
  fan_mesh.setOutputMode (pcl::fan_mesh::OutputMode::fans);
  pcl::PolygonMesh mesh;
  fan_mesh.reconstruct (mesh);
  ASSERT_GT (mesh.polygons.size(), 100000u);
  compareWithReference ("fan_mesh_fans", mesh, gt_);
}

TEST_F (MetricsAgainstEvalMesh, GreedyProjectionOfTheHorseWithinOnePercent)
{
  pcl::PolygonMesh mesh;
  greedyProjection (
      cloud_, greedyProjectionParametersFor (meanSpacing (gt_.vertices)), mesh);
  ASSERT_GT (mesh.polygons.size(), 50000u);
  compareWithReference ("gp3", mesh, gt_);
}
