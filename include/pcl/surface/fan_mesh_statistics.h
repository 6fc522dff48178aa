/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#pragma once

#include <cstddef>
#include <ostream>

namespace pcl {
/** \brief What one FanMeshReconstruction run did, step by step. */
struct FanMeshStatistics {
  /// points taking part: the finite ones (of the indices, when given)
  std::size_t points = 0;
  std::size_t centers = 0;       ///< points used as a fan centre (§3.2)
  std::size_t fans_dropped = 0;  ///< fans that dropped a neighbour (§4.2)
  std::size_t fans_inserted = 0; ///< fans that inserted a further neighbour (§4.3)
  /// fans that searched up to the insertion limit for one
  std::size_t fans_searched_far = 0;
  /// fans that tried the largest-eigenvalue plane (§4.3)
  std::size_t fans_sharp_edge_tried = 0;
  std::size_t fans_sharp_edge = 0; ///< fans kept on that rebuilt plane
  std::size_t fans_boundary = 0;   ///< fans left with an open gap: a boundary (§4.3)
  std::size_t triangles_before_tsr = 0; ///< triangles of all fans
  /// rejected by the Triangle Selection Record as duplicates (§5)
  std::size_t duplicates_removed = 0;
  std::size_t overlaps_skipped = 0; ///< rejected as overlapping (§5, when enabled)
  /// duplicates between batches removed when they were merged
  std::size_t seam_duplicates_removed = 0;
  /// batches of the walk meshed independently (setPointsPerBatch)
  std::size_t batches = 0;
  std::size_t triangles = 0; ///< triangles in the output

  /** \brief Add the counts of a part (a batch) of the run; points and batches are not
   * counted. */
  inline FanMeshStatistics&
  operator+= (const FanMeshStatistics& part)
  {
    centers += part.centers;
    fans_dropped += part.fans_dropped;
    fans_inserted += part.fans_inserted;
    fans_searched_far += part.fans_searched_far;
    fans_sharp_edge_tried += part.fans_sharp_edge_tried;
    fans_sharp_edge += part.fans_sharp_edge;
    fans_boundary += part.fans_boundary;
    triangles_before_tsr += part.triangles_before_tsr;
    duplicates_removed += part.duplicates_removed;
    overlaps_skipped += part.overlaps_skipped;
    return (*this);
  }

  /** \brief Share of the points used as centres (the paper: below 70 %). */
  inline double
  centerFraction () const
  {
    return (points == 0 ? 0.0
                        : static_cast<double> (centers) / static_cast<double> (points));
  }
};

/** \brief One line per figure, e.g. for a command-line tool. */
inline std::ostream&
operator<< (std::ostream& os, const FanMeshStatistics& s)
{
  const auto pct = [&] (std::size_t part, std::size_t whole) {
    return (whole == 0
                ? 0.0
                : 100.0 * static_cast<double> (part) / static_cast<double> (whole));
  };
  os << "points               " << s.points << '\n'
     << "centers              " << s.centers << " (" << pct (s.centers, s.points)
     << " %)\n"
     << "fans dropped         " << s.fans_dropped << '\n'
     << "fans inserted        " << s.fans_inserted << '\n'
     << "fans searched far    " << s.fans_searched_far << '\n'
     << "fans sharp edge      " << s.fans_sharp_edge << " of "
     << s.fans_sharp_edge_tried << " tried\n"
     << "fans boundary        " << s.fans_boundary << '\n'
     << "triangles before TSR " << s.triangles_before_tsr << '\n'
     << "duplicates removed   " << s.duplicates_removed << " ("
     << pct (s.duplicates_removed, s.triangles_before_tsr) << " %)\n"
     << "overlaps skipped     " << s.overlaps_skipped << '\n'
     << "batches              " << s.batches << " (seam duplicates removed "
     << s.seam_duplicates_removed << ")\n"
     << "triangles            " << s.triangles << '\n';
  return (os);
}
} // namespace pcl
