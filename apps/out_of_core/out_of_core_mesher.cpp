/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "out_of_core/out_of_core_mesher.h"

#include <pcl/common/time.h>
#include <pcl/surface/fan_mesh/far_points.h>
#include <pcl/surface/fan_mesh/tile_grid.h>
#include <pcl/surface/fan_mesh_tiler.h>

#include "io/atomic_file.h"
#include "io/cloud_stream.h"
#include "io/file_names.h"
#include "io/point_fields.h"
#include "io/printable_text.h"
#include "out_of_core/piece_files.h"
#include "out_of_core/piece_manifold.h"
#include "out_of_core/streamed_mesh_writer.h"
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <filesystem>
#include <limits>
#include <mutex>
#include <numeric>
#include <system_error>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace {
namespace fs = std::filesystem;
using Tiler = pcl::FanMeshTiler<pcl::PointXYZ>;
constexpr std::size_t block_points = 65536;

/** What the first pass learns: bounds of the finite points and every stride-th finite
 * point. */
struct FirstPass {
  Eigen::Vector3f lower{Eigen::Vector3f::Constant (std::numeric_limits<float>::max())};
  Eigen::Vector3f upper{Eigen::Vector3f::Constant (-std::numeric_limits<float>::max())};
  std::size_t finite = 0, stride = 1;
  pcl::PointCloud<pcl::PointXYZ>::Ptr sample{new pcl::PointCloud<pcl::PointXYZ>};
};

/** Where a piece's points are meshed. Float coordinates relative to one origin for the
 * whole cloud hold its file's precision near the origin only (float_exact_reach). A
 * cloud with double axes that reaches further (a city, a country) has each piece meshed
 * relative to its own tile's centre, from the file's values, and tiles at most
 * float_exact_reach wide, so that every piece keeps the precision it has near the
 * origin; the output keeps the file's values either way. Other clouds are meshed
 * relative to the stream's origin, as read. */
class PieceFrames {
public:
  /** Frames for the tiles of \a grid over \a pass's bounds, relative to \a stream's
   * origin. */
  PieceFrames (const fan_mesh_tools::CloudStream& stream,
               const FirstPass& pass,
               const pcl::fan_mesh::TileGrid& grid)
  : grid_ (grid), origin_ (stream.origin()), own_ (needed (stream, pass))
  {}

  /** Whether the pieces of \a stream, of \a pass's bounds, get origins of their own. */
  static bool
  needed (const fan_mesh_tools::CloudStream& stream, const FirstPass& pass)
  {
    return (stream.hasDoubleAxes() && std::max (pass.lower.cwiseAbs().maxCoeff(),
                                                pass.upper.cwiseAbs().maxCoeff()) >
                                          fan_mesh_tools::float_exact_reach);
  }

  /** Whether pieces are meshed relative to their own tiles' centres. */
  inline bool
  ownOrigins () const
  {
    return (own_);
  }

  /** The position in \a tile's piece of a point at \a p relative to the stream's
   * origin, of file values \a exact (read when ownOrigins ()). */
  inline Eigen::Vector3f
  position (std::uint32_t tile,
            const Eigen::Vector3f& p,
            const Eigen::Vector3d* exact) const
  {
    if (!own_ || !exact)
      return (p);
    return ((*exact - origin_ - grid_.tileCenter (tile)).cast<float>());
  }

  /** What \a tile's piece positions are off the stream's frame by. */
  inline Eigen::Vector3d
  offset (std::uint32_t tile) const
  {
    return (own_ ? grid_.tileCenter (tile) : Eigen::Vector3d::Zero());
  }

  /** \a bound (relative to the stream's origin) in \a tile's piece. */
  inline Eigen::Vector3f
  bound (std::uint32_t tile, const Eigen::Vector3f& bound) const
  {
    return (own_ ? (bound.cast<double>() - grid_.tileCenter (tile)).cast<float>()
                 : bound);
  }

private:
  const pcl::fan_mesh::TileGrid& grid_;
  Eigen::Vector3d origin_;
  bool own_;
};

/** Set by stopOutOfCore (from a signal handler): the passes end at their next block or
 * piece. */
std::atomic<bool> stop_requested{false};

/** The error of a write to the output that failed, and why (errno, just after it). */
std::string
outputFailure (const fan_mesh_tools::OutOfCoreSettings& settings)
{
  return ("cannot write '" + settings.output + "': " + fan_mesh_tools::writeFailure());
}

bool
stopped (std::string& error)
{
  if (!stop_requested.load())
    return (false);
  error = "interrupted";
  return (true);
}

/** Narrow the first pass' bounds to the bulk of the cloud (pcl::fan_mesh::FarPointRule:
 * the tiles cover it, and a far point falls in an outer tile), in one more pass when
 * the bounds reach far enough out of the sample's robust box to hold a far point. */
bool
findBulk (fan_mesh_tools::CloudStream& stream, FirstPass& pass, std::string& error)
{
  std::vector<Eigen::Vector3f> sample;
  for (const pcl::PointXYZ& p : *pass.sample)
    sample.push_back (p.getVector3fMap());
  Eigen::Vector3d lower, upper;
  pcl::fan_mesh::robustBox (sample, lower, upper);
  pcl::fan_mesh::FarPointRule rule (lower, upper);
  if (!rule.canSeparate (pass.lower, pass.upper))
    return (true);
  std::vector<Eigen::Vector3f> block;
  while (!stopped (error) && stream.read (block, block_points, error) && !block.empty())
    for (const Eigen::Vector3f& p : block)
      if (p.allFinite())
        rule.add (p);
  if (!error.empty())
    return (false);
  rule.finish();
  if (rule.separates()) {
    pass.lower = rule.bulkLower();
    pass.upper = rule.bulkUpper();
  }
  return (stream.rewind (error));
}

bool
scanCloud (fan_mesh_tools::CloudStream& stream,
           std::size_t max_sample,
           FirstPass& pass,
           std::string& error)
{
  pass.stride =
      std::max<std::size_t> (1, (stream.size() + max_sample - 1) / max_sample);
  std::vector<Eigen::Vector3f> block;
  while (!stopped (error) && stream.read (block, block_points, error) && !block.empty())
    for (const Eigen::Vector3f& p : block)
      if (p.allFinite()) {
        pass.lower = pass.lower.cwiseMin (p);
        pass.upper = pass.upper.cwiseMax (p);
        if (pass.finite++ % pass.stride == 0)
          pass.sample->push_back (pcl::PointXYZ (p.x(), p.y(), p.z()));
      }
  if (!error.empty())
    return (false);
  if (pass.finite == 0)
    error = "no finite point in the cloud";
  return (pass.finite > 0 && stream.rewind (error) && findBulk (stream, pass, error));
}

/** The largest piece (core + halo) with tiles of \a side, estimated from the sample;
 * only tiles with a core point count, so the count map is never larger than the sample.
 */
double
largestPiece (const FirstPass& pass, double side, double halo)
{
  pcl::fan_mesh::TileGrid grid;
  if (!grid.setup (pass.lower, pass.upper, side, halo))
    return (std::numeric_limits<double>::infinity());
  // Counts by tile: a flat array for the usual sides, a map when the grid is much
  // larger than the sample. \a counterOf (tile) is the tile's count, or null for a tile
  // without a core point.
  std::size_t largest = 0;
  const auto countPieces = [&] (const auto& counterOf) {
    for (const pcl::PointXYZ& p : *pass.sample)
      grid.forEachPiece (p.getVector3fMap(), [&] (std::uint32_t tile, bool) {
        if (std::size_t* count = counterOf (tile))
          largest = std::max (largest, ++*count);
      });
  };
  if (grid.size() <= 4 * pass.sample->size()) {
    const std::size_t no_core = std::numeric_limits<std::size_t>::max();
    std::vector<std::size_t> counts (grid.size(), no_core);
    for (const pcl::PointXYZ& p : *pass.sample)
      counts[grid.coreTile (p.getVector3fMap())] = 0;
    countPieces ([&] (std::uint32_t tile) {
      return (counts[tile] == no_core ? nullptr : &counts[tile]);
    });
  }
  else {
    std::unordered_map<std::uint32_t, std::size_t> counts;
    for (const pcl::PointXYZ& p : *pass.sample)
      counts.emplace (grid.coreTile (p.getVector3fMap()), 0);
    countPieces ([&] (std::uint32_t tile) {
      const auto found = counts.find (tile);
      return (found == counts.end() ? nullptr : &found->second);
    });
  }
  return (static_cast<double> (largest) * static_cast<double> (pass.stride));
}

/** Pieces a layout may have (a file each). */
constexpr std::size_t max_pieces = 100000;

/** [low, high] (logarithms of tile sides) narrowed to within 1e-3 around where \a
 * larger starts to hold, given that it does not at \a low and does at \a high (and
 * holds for larger sides). */
template <typename Predicate>
std::pair<double, double>
narrow (double low, double high, const Predicate& larger)
{
  for (int step = 0; step < 60 && high - low > 1e-3; ++step) {
    const double middle = 0.5 * (low + high);
    (larger (middle) ? high : low) = middle;
  }
  return {low, high};
}

/** Halo from the sample's K-th neighbour distance (a surface: distances scale as 1 /
 * sqrt (density)), tile side the largest whose pieces fit \a max_piece points, no
 * smaller than min_side (below) and than the grid can hold (a small halo on a large
 * cloud would otherwise start the search at more tiles than TileGrid::maxTiles ()). */
bool
layTiles (const fan_mesh_tools::OutOfCoreSettings& settings,
          const FirstPass& pass,
          std::size_t max_piece,
          double max_side,
          pcl::fan_mesh::TileGrid& grid,
          std::string& error)
{
  pcl::Indices all (pass.sample->size());
  for (std::size_t i = 0; i < all.size(); ++i)
    all[i] = static_cast<pcl::index_t> (i);
  // The K-th neighbour distance of pcl::FanMeshTiler::estimateNeighborDistance, not
  // eval's meanSpacing (the nearest one's): -halo_scale counts what
  // FanMeshTiler::setHaloScale counts.
  const double halo =
      settings.halo > 0.0
          ? settings.halo
          : (settings.halo_scale > 0.0 ? settings.halo_scale
             : settings.manifold       ? 8.0
                                       : 16.0) *
                Tiler::estimateNeighborDistance (pass.sample, all, settings.k) /
                std::sqrt (static_cast<double> (pass.stride));
  // Tiles of a manifold mesh are wider than two halos (phaseOf), others at least half
  // the halo (smaller tiles would spend the budget on halos).
  const double min_side = settings.manifold ? 2.5 * halo : halo / 2.0;
  double side = settings.tile_size;
  if (!(side > 0.0)) {
    const double extent =
        std::max (static_cast<double> ((pass.upper - pass.lower).maxCoeff()), 1e-30);
    double high = std::log (std::min (extent * 1.01, max_side)),
           low = std::min (high, std::log (std::max (min_side, extent * 1e-6)));
    const auto tooLarge = [&] (double log_side) {
      return (largestPiece (pass, std::exp (log_side), halo) >
              static_cast<double> (max_piece));
    };
    const auto gridHolds = [&] (double log_side) {
      pcl::fan_mesh::TileGrid trial;
      return (trial.setup (pass.lower, pass.upper, std::exp (log_side), halo));
    };
    if (!gridHolds (low))
      low = narrow (low, high, gridHolds).second;
    // The smallest sides are checked last: in tiles smaller than the halo, every point
    // falls in many pieces, and counting them takes longer than the rest of the search.
    low = tooLarge (high) ? narrow (low, high, tooLarge).first : high;
    if (tooLarge (low)) {
      error = "the memory budget is too small: pieces of " +
              std::to_string (max_piece) + " points cannot hold a tile" +
              (halo > 0.0 ? " with its halo of " + fan_mesh_tools::numberText (halo)
                          : " (the points have no spacing to cut tiles by: they are "
                            "copies of a few positions)");
      return (false);
    }
    side = std::exp (low);
  }
  if (settings.tile_size > max_side) {
    error = "-tile " + fan_mesh_tools::numberText (settings.tile_size) +
            " is wider than the " + fan_mesh_tools::numberText (max_side) +
            " a piece of this cloud may be: its double coordinates reach so far that "
            "each piece is meshed relative to its own centre";
    return (false);
  }
  if (settings.tile_size > 0.0 && settings.tile_size < halo) {
    error =
        "-tile " + fan_mesh_tools::numberText (settings.tile_size) +
        " is smaller than the halo " + fan_mesh_tools::numberText (halo) +
        ": every piece would be mostly halo (give a larger -tile or a smaller -halo)";
    return (false);
  }
  if (settings.tile_size > 0.0 && settings.tile_size < min_side) {
    error = "-tile " + fan_mesh_tools::numberText (settings.tile_size) +
            " is under 2.5 halos (" + fan_mesh_tools::numberText (min_side) +
            "): the pieces of a manifold mesh meshed side by side would share points "
            "(give a larger -tile, a smaller -halo, or -output fans)";
    return (false);
  }
  if (!grid.setup (pass.lower, pass.upper, side, halo)) {
    error = "cannot lay tiles of " + std::to_string (side) + " with a halo of " +
            std::to_string (halo) + " over the cloud (at most " +
            std::to_string (pcl::fan_mesh::TileGrid::maxTiles()) + " tiles)";
    return (false);
  }
  // A given tile side may cut the cloud into more pieces than files are worth.
  std::unordered_set<std::uint32_t> occupied;
  for (const pcl::PointXYZ& p : *pass.sample)
    if (occupied.insert (grid.coreTile (p.getVector3fMap())).second &&
        occupied.size() > max_pieces) {
      error = "-tile " + std::to_string (side) + " cuts the cloud into more than " +
              std::to_string (max_pieces) + " pieces: give a larger -tile";
      return (false);
    }
  return (true);
}

/** Second pass: every finite point into its core piece and the halos it falls in; every
 * point to the output (\a write_points (block, exact): the positions relative to the
 * stream's origin and, for a cloud with double axes, the file's values; it sets \a
 * error when it fails). */
template <typename WritePoints>
bool
distribute (fan_mesh_tools::CloudStream& stream,
            const pcl::fan_mesh::TileGrid& grid,
            const PieceFrames& frames,
            fan_mesh_tools::PieceWriter& pieces,
            const WritePoints& write_points,
            std::string& error)
{
  std::vector<Eigen::Vector3f> block;
  std::vector<Eigen::Vector3d> exact;
  std::vector<Eigen::Vector3d>* const file_values =
      stream.hasDoubleAxes() ? &exact : nullptr;
  std::uint32_t index = 0;
  bool written = true, output = true;
  while (written && output && !stopped (error) &&
         stream.read (block, block_points, error, file_values) && !block.empty()) {
    for (std::size_t i = 0; i < block.size(); ++i) {
      const Eigen::Vector3f& p = block[i];
      const Eigen::Vector3d* values = file_values ? &exact[i] : nullptr;
      if (p.allFinite())
        grid.forEachPiece (p, [&] (std::uint32_t tile, bool core) {
          written = pieces.add (tile, index, frames.position (tile, p, values), core) &&
                    written;
        });
      ++index;
    }
    output = write_points (block, exact);
  }
  written = pieces.close() && written;
  if (!written)
    error = "cannot write the piece files: " + fan_mesh_tools::writeFailure();
  return (written && output && error.empty());
}

/** Pieces meshed side by side, each within its share of the budget. The layout follows
 * from the budget alone, so that the output is the same for any thread count; two, so
 * that one piece's serial parts (its file read, its triangles turned into the output's,
 * its search's serial build) overlap the other's meshing. */
constexpr int pieces_in_memory = 2;

/** The phase of \a tile in a manifold mesh: pieces whose tiles differ by one along
 * no axis (their tiles' cells of the same parity along each) are meshed side by side,
 * each around the triangles of the earlier phases; with tiles wider than two halos, no
 * point is in two pieces of one phase. */
int
phaseOf (const pcl::fan_mesh::TileGrid& grid, std::uint32_t tile)
{
  const std::array<int, 3> cell = grid.cellOf (tile);
  return ((cell[0] & 1) | (cell[1] & 1) << 1 | (cell[2] & 1) << 2);
}

/** What the pieces of a manifold mesh share, in the order they are written: the
 * triangles given to later pieces, and the parts with their links. */
struct SharedSeams {
  std::unordered_map<std::uint32_t, std::vector<fan_mesh_tools::GivenTriangle>> given;
  fan_mesh_tools::PartOrientation parts;
  /// the links of the pieces written in the current phase, made when it is complete
  std::vector<fan_mesh_tools::PieceManifold::Link> pending;
  std::vector<std::pair<std::size_t, std::size_t>> faces; ///< per part: first, count
  /// per schedule position, what a piece done but not yet written gives
  std::unordered_map<std::size_t, fan_mesh_tools::PieceManifold> done;
  std::size_t written = 0; ///< pieces written
};

/** Mesh the pieces, up to pieces_in_memory at a time (each by a worker of its own, with
 * a piece file of its own; the workers share \a threads), the largest pieces first
 * (in manifold mode, phase after phase); each piece's kept triangles go to \a out in
 * that order, whatever order the pieces finish in, so that the output depends on the
 * layout only. */
bool
meshPieces (const fan_mesh_tools::OutOfCoreSettings& settings,
            const fs::path& folder,
            const FirstPass& pass,
            const fan_mesh_tools::CloudStream& stream,
            const pcl::fan_mesh::TileGrid& grid,
            const PieceFrames& frames,
            const fan_mesh_tools::PieceWriter& pieces,
            int threads,
            fan_mesh_tools::StreamedMeshWriter& out,
            fan_mesh_tools::OutOfCoreReport& report,
            std::string& error)
{
  const std::vector<std::pair<std::uint32_t, std::pair<std::size_t, std::size_t>>>
      jobs (pieces.counts().begin(), pieces.counts().end());
  std::mutex mutex, writing;
  std::condition_variable phase_done;
  const bool manifold = settings.manifold;
  const auto phase = [&] (std::size_t job) {
    return (manifold ? phaseOf (grid, jobs[job].first) : 0);
  };
  // Largest pieces first (the workers finish together); ties in tile order.
  std::vector<std::size_t> schedule (jobs.size());
  std::iota (schedule.begin(), schedule.end(), std::size_t (0));
  std::stable_sort (
      schedule.begin(), schedule.end(), [&] (std::size_t a, std::size_t b) {
        return (std::make_pair (phase (a), jobs[b].second.first) <
                std::make_pair (phase (b), jobs[a].second.first));
      });
  // Per schedule position, the position its phase starts at.
  std::vector<std::size_t> phase_start (schedule.size(), 0);
  std::unordered_map<std::uint32_t, int> tile_phase;
  for (std::size_t i = 0; i < schedule.size(); ++i) {
    phase_start[i] = i > 0 && phase (schedule[i]) == phase (schedule[i - 1])
                         ? phase_start[i - 1]
                         : i;
    tile_phase.emplace (jobs[schedule[i]].first, phase (schedule[i]));
  }
  SharedSeams shared;
  const Eigen::Vector3d viewpoint = -stream.origin(); // the file's origin
  if (manifold)
    out.setWrittenCallback ([&] (std::size_t position,
                                 const fan_mesh_tools::PieceTriangles&,
                                 std::size_t first_face) {
      std::lock_guard<std::mutex> lock (mutex);
      const auto found = shared.done.find (position);
      const fan_mesh_tools::PieceManifold& piece = found->second;
      std::vector<std::uint32_t> part_of (piece.triangles.size());
      std::size_t at = 0;
      std::vector<std::uint32_t> ids;
      for (std::size_t p = 0; p < piece.part_sizes.size(); ++p) {
        ids.push_back (shared.parts.add (piece.part_figures[p]));
        shared.faces.emplace_back (first_face + at, piece.part_sizes[p]);
        std::fill_n (part_of.begin() + at, piece.part_sizes[p], ids.back());
        at += piece.part_sizes[p];
      }
      for (const auto& link : piece.links)
        shared.pending.push_back ({ids[link.part], link.given_part, link.against});
      for (const auto& route : piece.routes)
        shared.given[route.tile].push_back (
            {piece.triangles[route.triangle], part_of[route.triangle]});
      shared.done.erase (found);
      ++shared.written;
      if (shared.written == schedule.size() ||
          phase_start[shared.written] == shared.written) {
        for (const auto& link : shared.pending)
          report.orientation_conflicts +=
              !shared.parts.link (link.part, link.given_part, link.against);
        shared.pending.clear();
        phase_done.notify_all();
      }
    });
  std::size_t next_job = 0;
  bool failed = false;
  const auto work = [&] (int worker_threads) {
    pcl::FanMeshReconstruction<pcl::PointXYZ> reconstruction;
    reconstruction.setK (settings.k);
    reconstruction.setNumberOfThreads (static_cast<unsigned int> (worker_threads));
    fan_mesh_tools::LoadedPiece piece;
    Tiler::TriangleList kept;
    fan_mesh_tools::PieceManifold meshed;
    std::vector<fan_mesh_tools::GivenTriangle> given;
    std::vector<std::pair<std::uint32_t, bool>> given_components;
    for (;;) {
      std::size_t position;
      {
        std::unique_lock<std::mutex> lock (mutex);
        if (!failed && stopped (error)) {
          failed = true;
          phase_done.notify_all();
        }
        if (failed || next_job == jobs.size())
          return;
        position = next_job++;
        // A phase starts once the pieces of the earlier ones are written.
        phase_done.wait (
            lock, [&] { return (failed || shared.written >= phase_start[position]); });
        if (failed)
          return;
        given.clear();
        given_components.clear();
        const auto found = shared.given.find (jobs[schedule[position]].first);
        if (found != shared.given.end()) {
          given.swap (found->second);
          shared.given.erase (found);
          for (const auto& t : given)
            given_components.push_back (shared.parts.find (t.part));
        }
      }
      const auto& [tile, count] = jobs[schedule[position]];
      const std::string path =
          fan_mesh_tools::PieceWriter::pathOf (folder.string(), tile);
      const bool loaded =
          count.second == 0 || fan_mesh_tools::loadPiece (path, count.first, piece);
      std::remove (path.c_str());
      fan_mesh_tools::PieceTriangles triangles;
      meshed = fan_mesh_tools::PieceManifold();
      bool meshed_piece = true;
      if (loaded && count.second > 0) { // a file of halo points only is no piece
        if (manifold) {
          fan_mesh_tools::PieceSeams seams;
          seams.grid = &grid;
          seams.tile = tile;
          seams.offset = frames.offset (tile);
          seams.viewpoint = viewpoint;
          const int own_phase = tile_phase.at (tile);
          seams.meshed_before = [&] (std::uint32_t t) {
            const auto found = tile_phase.find (t);
            return (found != tile_phase.end() && found->second < own_phase);
          };
          seams.meshed_after = [&] (std::uint32_t t) {
            const auto found = tile_phase.find (t);
            return (found != tile_phase.end() && found->second > own_phase);
          };
          meshed_piece =
              fan_mesh_tools::meshPieceManifold (reconstruction,
                                                 piece,
                                                 frames.bound (tile, pass.lower),
                                                 frames.bound (tile, pass.upper),
                                                 given,
                                                 given_components,
                                                 seams,
                                                 meshed);
          triangles.assignInner (meshed.triangles);
        }
        else {
          Tiler::meshPiece (reconstruction,
                            piece.cloud,
                            piece.core,
                            frames.bound (tile, pass.lower),
                            frames.bound (tile, pass.upper),
                            Tiler::SeamRule::core_center,
                            kept);
          triangles.assign (kept, piece);
        }
      }
      {
        std::lock_guard<std::mutex> lock (mutex);
        if (!loaded || !meshed_piece || failed) {
          if (!failed)
            error = loaded ? "cannot mesh the piece of tile " + std::to_string (tile)
                           : "cannot read the piece file '" + path + "'";
          failed = true;
          phase_done.notify_all();
          return;
        }
        if (count.second > 0) {
          ++report.pieces;
          report.max_piece_points = std::max (report.max_piece_points, count.first);
        }
        report.triangles += triangles.size();
        report.seam_triangles += triangles.seam.size();
        report.given_triangles += meshed.given_used;
        if (manifold)
          shared.done.emplace (position, std::move (meshed));
      }
      std::lock_guard<std::mutex> lock (writing);
      if (!out.pieceDone (position, std::move (triangles), report)) {
        std::lock_guard<std::mutex> failing (mutex);
        error = outputFailure (settings);
        failed = true;
        phase_done.notify_all();
        return;
      }
    }
  };
  const int workers = std::clamp (threads, 1, pieces_in_memory);
  std::vector<std::thread> others;
  for (int w = 1; w < workers; ++w)
    others.emplace_back (work, threads / workers);
  work (threads / workers + threads % workers);
  for (std::thread& other : others)
    other.join();
  if (failed || !manifold)
    return (!failed);
  // Each component turned as the rule says, part by part.
  const std::vector<std::uint8_t> turns = shared.parts.turns();
  report.parts = turns.size();
  for (std::size_t p = 0; p < turns.size(); ++p)
    if (turns[p]) {
      ++report.parts_turned;
      if (!out.turnFaces (shared.faces[p].first, shared.faces[p].second)) {
        error = outputFailure (settings);
        return (false);
      }
    }
  return (true);
}
} // namespace

void
fan_mesh_tools::stopOutOfCore()
{
  stop_requested.store (true);
}

bool
fan_mesh_tools::meshOutOfCore (const OutOfCoreSettings& settings,
                               OutOfCoreReport& report,
                               std::string& error)
{
  report = OutOfCoreReport();
  error.clear();
  if (!(settings.memory_mb >= 4.0 && settings.memory_mb <= 1e7) || settings.k < 3 ||
      settings.k > 64 || !(settings.halo_scale >= 0.0) ||
      !(settings.tile_size >= 0.0) || !(settings.halo >= 0.0) || settings.threads < 0 ||
      settings.threads > 1024) {
    error = "-memory_mb must be 4 to 1e7, -k 3 to 64, -halo_scale 0 or more, -tile and "
            "-halo 0 or more, -threads 0 to 1024";
    return (false);
  }
  const double physical_mb = static_cast<double> (sysconf (_SC_PHYS_PAGES)) *
                             static_cast<double> (sysconf (_SC_PAGESIZE)) /
                             (1024.0 * 1024.0);
  if (physical_mb > 0.0 && settings.memory_mb > physical_mb) {
    error = "-memory_mb " +
            std::to_string (static_cast<long long> (settings.memory_mb)) +
            " is more than this machine's memory (" +
            std::to_string (static_cast<long long> (physical_mb)) + " MB)";
    return (false);
  }
  if (sameFile (settings.input, settings.output)) {
    error = "the output would overwrite the input '" + settings.input + "'";
    return (false);
  }
  if (!checkWritableTarget (settings.output, error))
    return (false);
  CloudStream stream;
  if (!stream.open (settings.input, error))
    return (false);
  if (stream.size() >= (std::size_t (1) << 31)) {
    error = "'" + settings.input + "' has more than 2^31 points";
    return (false);
  }
  report.points = stream.size();
  const double budget = settings.memory_mb * 1024.0 * 1024.0;
  const int threads =
      settings.threads > 0
          ? settings.threads
          : std::max (1, static_cast<int> (std::thread::hardware_concurrency()));
  FirstPass pass;
  pcl::fan_mesh::TileGrid grid;
  bool laid = false;
  pcl::StopWatch stage;
  if (!scanCloud (
          stream,
          static_cast<std::size_t> (std::clamp (budget / 8.0 / 64.0, 1000.0, 200000.0)),
          pass,
          error))
    error = "'" + settings.input + "': " + error;
  else
    laid = layTiles (
        settings,
        pass,
        static_cast<std::size_t> (
            0.6 * budget /
            (settings.manifold ? manifold_bytes_per_point : mesh_bytes_per_point) /
            pieces_in_memory),
        PieceFrames::needed (stream, pass)
            ? static_cast<double> (fan_mesh_tools::float_exact_reach)
            : std::numeric_limits<double>::infinity(),
        grid,
        error);
  report.scan_seconds = stage.getTimeSeconds();
  if (!laid)
    return (false);
  report.tile_size = grid.tileSize();
  report.halo = grid.halo();

  // The piece files in a folder beside the output, the output written beside it and
  // renamed onto it at the end: both removed on a failure or a stop (stopOutOfCore).
  TemporaryFile scratch (settings.output, ".tiles", "", false);
  TemporaryFile partial (settings.output, ".tiles", ".ply", true);
  std::error_code failure;
  if (!fs::create_directory (scratch.path(), failure)) {
    error = "cannot create the folder '" + scratch.path().string() + "'";
    return (false);
  }
  {
    StreamedMeshWriter out;
    if (!out.open (partial.path(), stream.size(), stream.hasDoubleAxes())) {
      error = outputFailure (settings);
      return (false);
    }
    // A quarter of the budget, or less when the cloud's records (about one and a bit
    // per point) fit.
    const double records_bytes =
        (2.0 * static_cast<double> (stream.size()) + 1024.0) *
        (3 * sizeof (PieceRecord) + 2 * sizeof (std::uint32_t));
    PieceWriter pieces (
        scratch.path().string(),
        static_cast<std::size_t> (std::min (budget / 4.0, records_bytes)));
    bool done = false;
    const auto writePoints = [&] (const std::vector<Eigen::Vector3f>& block,
                                  const std::vector<Eigen::Vector3d>& exact) {
      if (out.writePoints (block, exact))
        return (true);
      error = outputFailure (settings);
      return (false);
    };
    stage.reset();
    const PieceFrames frames (stream, pass, grid);
    report.own_origins = frames.ownOrigins();
    done = distribute (stream, grid, frames, pieces, writePoints, error);
    report.distribute_seconds = stage.getTimeSeconds();
    if (!done)
      return (false);
    pass.sample.reset (new pcl::PointCloud<pcl::PointXYZ>);
    stage.reset();
    done = meshPieces (settings,
                       scratch.path(),
                       pass,
                       stream,
                       grid,
                       frames,
                       pieces,
                       threads,
                       out,
                       report,
                       error);
    report.mesh_seconds = stage.getTimeSeconds();
    if (!done)
      return (false);
    if (report.triangles == report.seam_duplicates_removed) {
      error = "no triangle could be built from '" + settings.input +
              "' (too few, collinear or non-finite points)";
      return (false);
    }
    stage.reset();
    done = out.close();
    report.write_seconds = stage.getTimeSeconds();
    if (!done) {
      error = outputFailure (settings);
      return (false);
    }
  }
  return (partial.commit (error));
}
