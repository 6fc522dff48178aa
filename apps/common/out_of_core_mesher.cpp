/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "out_of_core_mesher.h"
#include "cloud_stream.h"
#include "piece_files.h"
#include "run_timing.h"

#include <pcl/surface/fan_mesh_tiler.h>
#include <pcl/surface/fan_mesh/tile_grid.h>
#include <pcl/surface/triangle_selection_record.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <numeric>
#include <system_error>
#include <thread>
#include <unistd.h>
#include <unordered_map>

namespace
{
  namespace fs = std::filesystem;
  using Tiler = pcl::FanMeshTiler<pcl::PointXYZ>;
  constexpr std::size_t block_points = 65536;

  /** A triangle kept from a piece, in cloud indices; seam when it touches a halo point of the piece. */
  struct TriangleRecord
  {
    std::int32_t v[3];
    std::uint32_t seam;
  };

  struct FileCloser
  {
    void operator() (std::FILE* file) const { std::fclose (file); }
  };
  using File = std::unique_ptr<std::FILE, FileCloser>;

  /** Removes its path (a folder and all in it) on the way out. */
  struct TemporaryPath
  {
    fs::path path;
    ~TemporaryPath () { std::error_code ignored; fs::remove_all (path, ignored); }
  };

  /** What the first pass learns: bounds of the finite points and every stride-th finite point. */
  struct FirstPass
  {
    Eigen::Vector3f lower {Eigen::Vector3f::Constant (std::numeric_limits<float>::max ())};
    Eigen::Vector3f upper {Eigen::Vector3f::Constant (-std::numeric_limits<float>::max ())};
    std::size_t finite = 0, stride = 1;
    pcl::PointCloud<pcl::PointXYZ>::Ptr sample {new pcl::PointCloud<pcl::PointXYZ>};
  };

  bool
  scanCloud (fan_mesh_tools::CloudStream& stream, std::size_t max_sample, FirstPass& pass, std::string& error)
  {
    pass.stride = std::max<std::size_t> (1, (stream.size () + max_sample - 1) / max_sample);
    std::vector<Eigen::Vector3f> block;
    while (stream.read (block, block_points, error) && !block.empty ())
      for (const Eigen::Vector3f& p : block)
        if (p.allFinite ())
        {
          pass.lower = pass.lower.cwiseMin (p);
          pass.upper = pass.upper.cwiseMax (p);
          if (pass.finite++ % pass.stride == 0)
            pass.sample->push_back (pcl::PointXYZ (p.x (), p.y (), p.z ()));
        }
    if (!error.empty ())
      return (false);
    if (pass.finite == 0)
      error = "no finite point in the cloud";
    return (pass.finite > 0 && stream.rewind (error));
  }

  /** The largest piece (core + halo) with tiles of \a side, estimated from the sample; only tiles
    * with a core point count, so the count map is never larger than the sample. */
  double
  largestPiece (const FirstPass& pass, double side, double halo)
  {
    pcl::fan_mesh::TileGrid grid;
    if (!grid.setup (pass.lower, pass.upper, side, halo))
      return (std::numeric_limits<double>::infinity ());
    // Counts by tile: a flat array for the usual sides, a map when the grid is much larger than
    // the sample. \a counterOf (tile) is the tile's count, or null for a tile without a core point.
    std::size_t largest = 0;
    const auto countPieces = [&] (const auto& counterOf)
    {
      for (const pcl::PointXYZ& p : *pass.sample)
        grid.forEachPiece (p.getVector3fMap (), [&] (std::uint32_t tile, bool)
        {
          if (std::size_t* count = counterOf (tile))
            largest = std::max (largest, ++*count);
        });
    };
    if (grid.size () <= 4 * pass.sample->size ())
    {
      const std::size_t no_core = std::numeric_limits<std::size_t>::max ();
      std::vector<std::size_t> counts (grid.size (), no_core);
      for (const pcl::PointXYZ& p : *pass.sample)
        counts[grid.coreTile (p.getVector3fMap ())] = 0;
      countPieces ([&] (std::uint32_t tile) { return (counts[tile] == no_core ? nullptr : &counts[tile]); });
    }
    else
    {
      std::unordered_map<std::uint32_t, std::size_t> counts;
      for (const pcl::PointXYZ& p : *pass.sample)
        counts.emplace (grid.coreTile (p.getVector3fMap ()), 0);
      countPieces ([&] (std::uint32_t tile) {
        const auto found = counts.find (tile);
        return (found == counts.end () ? nullptr : &found->second);
      });
    }
    return (static_cast<double> (largest) * static_cast<double> (pass.stride));
  }

  /** Halo from the sample's K-th neighbour distance (a surface: distances scale as 1 / sqrt (density)),
    * tile side the largest whose pieces fit \a max_piece points, at least half the halo (smaller tiles
    * would spend the budget on halos). */
  bool
  layTiles (const fan_mesh_tools::OutOfCoreSettings& settings, const FirstPass& pass, std::size_t max_piece,
            pcl::fan_mesh::TileGrid& grid, std::string& error)
  {
    pcl::Indices all (pass.sample->size ());
    for (std::size_t i = 0; i < all.size (); ++i)
      all[i] = static_cast<pcl::index_t> (i);
    const double halo = settings.halo > 0.0 ? settings.halo
                        : settings.halo_scale * Tiler::estimateNeighborDistance (pass.sample, all, settings.k)
                          / std::sqrt (static_cast<double> (pass.stride));
    double side = settings.tile_size;
    if (!(side > 0.0))
    {
      const double extent = std::max (static_cast<double> ((pass.upper - pass.lower).maxCoeff ()), 1e-30);
      double low = std::log (std::max (halo / 2.0, extent * 1e-6)), high = std::log (extent * 1.01);
      if (largestPiece (pass, std::exp (high), halo) <= static_cast<double> (max_piece))
        low = high;
      else if (largestPiece (pass, std::exp (low), halo) > static_cast<double> (max_piece))
      {
        error = "the memory budget is too small: pieces of " + std::to_string (max_piece) +
                " points cannot hold a tile with its halo of " + std::to_string (halo);
        return (false);
      }
      for (int step = 0; step < 30 && high - low > 1e-3; ++step)
      {
        const double middle = 0.5 * (low + high);
        (largestPiece (pass, std::exp (middle), halo) <= static_cast<double> (max_piece) ? low : high) = middle;
      }
      side = std::exp (low);
    }
    if (!grid.setup (pass.lower, pass.upper, side, halo))
    {
      error = "cannot lay tiles of " + std::to_string (side) + " with a halo of " + std::to_string (halo);
      return (false);
    }
    return (true);
  }

  /** Second pass: every finite point into its core piece and the halos it falls in. */
  bool
  distribute (fan_mesh_tools::CloudStream& stream, const pcl::fan_mesh::TileGrid& grid,
              fan_mesh_tools::PieceWriter& pieces, std::string& error)
  {
    std::vector<Eigen::Vector3f> block;
    std::uint32_t index = 0;
    bool written = true;
    while (written && stream.read (block, block_points, error) && !block.empty ())
      for (const Eigen::Vector3f& p : block)
      {
        if (p.allFinite ())
          grid.forEachPiece (p, [&] (std::uint32_t tile, bool core) { written = pieces.add (tile, index, p, core) && written; });
        ++index;
      }
    written = pieces.close () && written;
    if (!written)
      error = "cannot write the piece files";
    return (written && error.empty () && stream.rewind (error));
  }

  /** Where a piece's triangles sit in a triangle file (records, in the order of its fans). */
  struct Span
  {
    std::size_t first = 0, count = 0;
  };

  /** The kept triangles on disk: all of them, and the seam ones once more (the seam record reads only
    * those), each file with a span per piece. */
  struct TriangleFiles
  {
    File all, seams;
    std::vector<Span> all_spans, seam_spans;
    std::size_t all_written = 0, seams_written = 0;

    /** Appends piece \a job's \a records and its \a seam ones. False when a write failed. */
    bool
    append (std::size_t job, const std::vector<TriangleRecord>& records, const std::vector<TriangleRecord>& seam)
    {
      all_spans[job] = {all_written, records.size ()};
      seam_spans[job] = {seams_written, seam.size ()};
      all_written += records.size ();
      seams_written += seam.size ();
      return (std::fwrite (records.data (), sizeof (TriangleRecord), records.size (), all.get ()) == records.size () &&
              std::fwrite (seam.data (), sizeof (TriangleRecord), seam.size (), seams.get ()) == seam.size ());
    }
  };

  /** Mesh the pieces, \a workers at a time (each on one thread, with a piece file of its own, the
    * largest pieces first); each piece appends its kept triangles to \a triangles when it is done,
    * and their spans (by piece, in tile order) say where: the files are read back in tile order, so
    * the output does not depend on the order the pieces finish in. */
  bool
  meshPieces (const fan_mesh_tools::OutOfCoreSettings& settings, const fs::path& folder, const FirstPass& pass,
              const fan_mesh_tools::PieceWriter& pieces, int workers, TriangleFiles& triangles,
              fan_mesh_tools::OutOfCoreReport& report, std::string& error)
  {
    const std::vector<std::pair<std::uint32_t, std::pair<std::size_t, std::size_t>>> jobs (pieces.counts ().begin (),
                                                                                            pieces.counts ().end ());
    triangles.all_spans.assign (jobs.size (), Span ());
    triangles.seam_spans.assign (jobs.size (), Span ());
    pcl::FanMeshReconstruction<pcl::PointXYZ> reconstruction;
    reconstruction.setK (settings.k);
    reconstruction.setNumberOfThreads (1);  // the workers are the threads
    std::mutex mutex;
    // Largest pieces first (the workers finish together); the spans keep the tile order.
    std::vector<std::size_t> schedule (jobs.size ());
    std::iota (schedule.begin (), schedule.end (), std::size_t (0));
    std::stable_sort (schedule.begin (), schedule.end (), [&] (std::size_t a, std::size_t b) {
      return (jobs[a].second.first > jobs[b].second.first);
    });
    std::size_t next_job = 0;
    bool failed = false;
    const auto work = [&] {
      fan_mesh_tools::LoadedPiece piece;
      Tiler::TriangleList kept;
      std::vector<TriangleRecord> records, seam;
      for (;;)
      {
        std::size_t job;
        {
          std::lock_guard<std::mutex> lock (mutex);
          if (failed || next_job == jobs.size ())
            return;
          job = schedule[next_job++];
        }
        const auto& [tile, count] = jobs[job];
        const std::string path = fan_mesh_tools::PieceWriter::pathOf (folder.string (), tile);
        const bool loaded = count.second == 0 || fan_mesh_tools::loadPiece (path, count.first, piece);
        std::remove (path.c_str ());
        records.clear ();
        seam.clear ();
        if (loaded && count.second > 0)  // a file of halo points only is no piece
        {
          Tiler::meshPiece (reconstruction, piece.cloud, piece.core, pass.lower, pass.upper, Tiler::SeamRule::core_center, kept);
          for (const auto& triangle : kept)
          {
            TriangleRecord record {};
            for (int c = 0; c < 3; ++c)
            {
              record.v[c] = static_cast<std::int32_t> (piece.cloud_index[triangle[c]]);
              record.seam |= !piece.core[triangle[c]];
            }
            records.push_back (record);
            if (record.seam)
              seam.push_back (record);
          }
        }
        std::lock_guard<std::mutex> lock (mutex);
        if (!loaded || failed)
        {
          if (!failed)
            error = "cannot read the piece file '" + path + "'";
          failed = true;
          return;
        }
        if (count.second > 0)
        {
          ++report.pieces;
          report.max_piece_points = std::max (report.max_piece_points, count.first);
        }
        report.triangles += records.size ();
        report.seam_triangles += seam.size ();
        if (!triangles.append (job, records, seam))
        {
          error = "cannot write the triangle file";
          failed = true;
          return;
        }
      }
    };
    std::vector<std::thread> threads;
    for (int w = 1; w < workers; ++w)
      threads.emplace_back (work);
    work ();
    for (std::thread& thread : threads)
      thread.join ();
    return (!failed && std::fflush (triangles.all.get ()) == 0 && std::fflush (triangles.seams.get ()) == 0);
  }

  /** Calls \a visit (records, count) on the triangle file's records block by block, piece by piece in
    * tile order. False when the file cannot be read. */
  template <typename Visit> bool
  forEachTriangleBlock (std::FILE* triangles, const std::vector<Span>& spans, Visit&& visit)
  {
    std::vector<TriangleRecord> block (block_points);
    for (const Span& span : spans)
    {
      if (span.count == 0)
        continue;
      if (std::fseek (triangles, static_cast<long> (span.first * sizeof (TriangleRecord)), SEEK_SET) != 0)
        return (false);
      for (std::size_t done = 0; done < span.count;)
      {
        const std::size_t count = std::min (block.size (), span.count - done);
        if (std::fread (block.data (), sizeof (TriangleRecord), count, triangles) != count)
          return (false);
        visit (block.data (), count);
        done += count;
      }
    }
    return (true);
  }

  /** Seams: which seam triangles (in tile order, from the seam file) are the first of their vertex set. The record is
    * keyed by compact vertex ids, so memory follows the seams, not the cloud. */
  bool
  firstSeamTriangles (const TriangleFiles& triangles, std::vector<bool>& first, fan_mesh_tools::OutOfCoreReport& report)
  {
    pcl::TriangleSelectionRecord record;
    std::unordered_map<std::int32_t, pcl::index_t> compact;
    first.clear ();
    return (forEachTriangleBlock (triangles.seams.get (), triangles.seam_spans, [&] (const TriangleRecord* block, std::size_t count) {
      for (std::size_t i = 0; i < count; ++i)
      {
        pcl::index_t v[3];
        for (int c = 0; c < 3; ++c)
          v[c] = compact.emplace (block[i].v[c], static_cast<pcl::index_t> (compact.size ())).first->second;
        first.push_back (record.insert (v[0], v[1], v[2]));
        report.seam_duplicates_removed += !first.back ();
      }
    }));
  }

  /** The output PLY: the input's points in order, then the triangles in tile order but the seam
    * duplicates. */
  bool
  writeMesh (fan_mesh_tools::CloudStream& stream, const TriangleFiles& triangles, const fs::path& path,
             fan_mesh_tools::OutOfCoreReport& report, std::string& error)
  {
    std::vector<bool> first;
    if (!firstSeamTriangles (triangles, first, report))
    {
      error = "cannot read the triangle file";
      return (false);
    }
    File out (std::fopen (path.c_str (), "wb"));
    if (!out)
    {
      error = "cannot write '" + path.string () + "'";
      return (false);
    }
    const std::size_t faces = report.triangles - report.seam_duplicates_removed;
    bool good = std::fprintf (out.get (), "ply\nformat binary_little_endian 1.0\ncomment pcl_fan_mesh_tiles\n"
                              "element vertex %zu\nproperty float x\nproperty float y\nproperty float z\n"
                              "element face %zu\nproperty list uchar int vertex_indices\nend_header\n",
                              stream.size (), faces) > 0;
    std::vector<Eigen::Vector3f> block;
    while (good && stream.read (block, block_points, error) && !block.empty ())
      good = std::fwrite (block.data (), sizeof (Eigen::Vector3f), block.size (), out.get ()) == block.size ();
    std::vector<unsigned char> bytes;
    std::size_t seam = 0;
    const bool read = good && forEachTriangleBlock (triangles.all.get (), triangles.all_spans, [&] (const TriangleRecord* records, std::size_t count) {
      bytes.clear ();
      for (std::size_t i = 0; i < count; ++i)
      {
        if (records[i].seam && !first[seam++])
          continue;
        bytes.push_back (3);
        const auto* v = reinterpret_cast<const unsigned char*> (records[i].v);
        bytes.insert (bytes.end (), v, v + sizeof (records[i].v));
      }
      good = good && std::fwrite (bytes.data (), 1, bytes.size (), out.get ()) == bytes.size ();
    });
    good = std::fclose (out.release ()) == 0 && good && read && error.empty ();
    if (!good && error.empty ())
      error = read ? "cannot write '" + path.string () + "'" : "cannot read the triangle file";
    return (good);
  }
} // namespace

bool
fan_mesh_tools::meshOutOfCore (const OutOfCoreSettings& settings, OutOfCoreReport& report, std::string& error)
{
  report = OutOfCoreReport ();
  error.clear ();
  if (!(settings.memory_mb >= 4.0 && settings.memory_mb <= 1e7) || settings.k < 3 || settings.k > 64 ||
      !(settings.halo_scale > 0.0) || !(settings.tile_size >= 0.0) || !(settings.halo >= 0.0) ||
      settings.threads < 0 || settings.threads > 1024)
  {
    error = "-memory_mb must be 4 to 1e7, -k 3 to 64, -halo_scale above 0, -tile and -halo 0 or more, -threads 0 to 1024";
    return (false);
  }
  CloudStream stream;
  if (!stream.open (settings.input, error))
    return (false);
  if (stream.size () >= (std::size_t (1) << 31))
  {
    error = "'" + settings.input + "' has more than 2^31 points";
    return (false);
  }
  report.points = stream.size ();
  const double budget = settings.memory_mb * 1024.0 * 1024.0;
  // Pieces are meshed side by side, one per thread, each within its share of the budget.
  const int workers = settings.threads > 0 ? settings.threads : std::max (1, static_cast<int> (std::thread::hardware_concurrency ()));
  FirstPass pass;
  pcl::fan_mesh::TileGrid grid;
  bool laid = false;
  report.scan_seconds = secondsOf ([&] {
    if (!scanCloud (stream, static_cast<std::size_t> (std::clamp (budget / 8.0 / 64.0, 1000.0, 200000.0)), pass, error))
      error = "'" + settings.input + "': " + error;
    else
      laid = layTiles (settings, pass, static_cast<std::size_t> (0.6 * budget / mesh_bytes_per_point / workers), grid, error);
  });
  if (!laid)
    return (false);
  report.tile_size = grid.tileSize ();
  report.halo = grid.halo ();

  const fs::path target (settings.output);
  const fs::path folder = target.has_parent_path () ? target.parent_path () : fs::path (".");
  const std::string tag = "." + target.stem ().string () + ".tiles" + std::to_string (getpid ());
  TemporaryPath scratch {folder / tag};
  TemporaryPath partial {folder / (tag + ".ply")};
  std::error_code failure;
  if (!fs::create_directory (scratch.path, failure))
  {
    error = "cannot create the folder '" + scratch.path.string () + "'";
    return (false);
  }
  {
    PieceWriter pieces (scratch.path.string (), static_cast<std::size_t> (budget / 4.0));
    bool done = false;
    report.distribute_seconds = secondsOf ([&] { done = distribute (stream, grid, pieces, error); });
    if (!done)
      return (false);
    pass.sample.reset (new pcl::PointCloud<pcl::PointXYZ>);
    TriangleFiles triangles;
    triangles.all.reset (std::fopen ((scratch.path / "triangles.bin").c_str (), "w+b"));
    triangles.seams.reset (std::fopen ((scratch.path / "seams.bin").c_str (), "w+b"));
    if (!triangles.all || !triangles.seams)
    {
      error = "cannot create the triangle files";
      return (false);
    }
    report.mesh_seconds = secondsOf ([&] { done = meshPieces (settings, scratch.path, pass, pieces, workers, triangles, report, error); });
    if (!done)
      return (false);
    report.write_seconds = secondsOf ([&] { done = writeMesh (stream, triangles, partial.path, report, error); });
    if (!done)
      return (false);
  }
  fs::rename (partial.path, target, failure);
  if (failure)
  {
    error = "cannot write '" + settings.output + "': " + failure.message ();
    return (false);
  }
  return (true);
}
