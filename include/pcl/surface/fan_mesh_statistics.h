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
  /// points given: the cloud's, or its indices when set
  std::size_t input_points = 0;
  /// points taking part: the finite ones of those given (copies included)
  std::size_t points = 0;
  /// of them, copies of another (the same position as a point of a smaller index): they
  /// make no fan of their own and no triangle uses them
  std::size_t copies = 0;
  /// of them, near copies of another (fan_mesh::removeNearCopies: by default within
  /// 0.05 of the distance from a point of a smaller index to its K-th neighbour): they
  /// take no part either
  std::size_t near_copies = 0;
  /// of them, far out from the bulk of the cloud (fan_mesh::FarPointRule): meshed apart
  /// from it, and counted in the figures below
  std::size_t far_points = 0;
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
  /// refused by the triangle screen: a longest edge far beyond the local spacing
  /// (setMaximumEdgeRatio)
  std::size_t spikes_removed = 0;
  /// refused by the triangle screen: seen edge-on from the sensor, and long
  /// (setMaximumViewAngle)
  std::size_t veils_removed = 0;
  // The manifold output (setOutputMode), made of the fans' triangles:
  std::size_t candidates = 0; ///< the fans' triangles the mesh was made of
  /// refused: an edge would have been in a third triangle
  std::size_t refused_edge = 0;
  /// refused: would have overlapped a triangle around one of its vertices (a surface
  /// covered twice, or a second fan at a vertex)
  std::size_t refused_overlap = 0;
  /// refused: would have joined a component to itself the other way round
  std::size_t refused_orientation = 0;
  /// taken, then removed: the smaller fans at a vertex that had more than one, and the
  /// rings around holes that were widened to be closed
  std::size_t removed_extra_fans = 0;
  /// taken, then removed: components of under 4 triangles beside one of 100 times as
  /// many
  std::size_t removed_slivers = 0;
  std::size_t holes_filled = 0;   ///< boundary loops closed
  std::size_t hole_triangles = 0; ///< triangles that closed them
  std::size_t boundary_loops = 0; ///< boundary loops left open (borders)
  /// edges flipped towards the Delaunay triangulation of the points
  std::size_t edges_flipped = 0;
  std::size_t components = 0;        ///< edge-connected components
  std::size_t closed_components = 0; ///< of them with no boundary edge
  std::size_t triangles = 0;         ///< triangles in the output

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

  /** \brief Add the figures of points meshed apart (far points, with their own
   * statistics); every count but the points given and taking part. */
  inline FanMeshStatistics&
  addMeshedApart (const FanMeshStatistics& part)
  {
    *this += part;
    copies += part.copies;
    near_copies += part.near_copies;
    far_points += part.far_points;
    seam_duplicates_removed += part.seam_duplicates_removed;
    batches += part.batches;
    spikes_removed += part.spikes_removed;
    veils_removed += part.veils_removed;
    candidates += part.candidates;
    refused_edge += part.refused_edge;
    refused_overlap += part.refused_overlap;
    refused_orientation += part.refused_orientation;
    removed_extra_fans += part.removed_extra_fans;
    removed_slivers += part.removed_slivers;
    holes_filled += part.holes_filled;
    hole_triangles += part.hole_triangles;
    boundary_loops += part.boundary_loops;
    edges_flipped += part.edges_flipped;
    components += part.components;
    closed_components += part.closed_components;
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
  os << "points               " << s.points << " finite of " << s.input_points
     << " given, " << s.copies << " of them copies of another";
  if (s.near_copies > 0)
    os << ", " << s.near_copies << " near copies";
  if (s.far_points > 0)
    os << ", " << s.far_points << " far out (meshed apart)";
  os << '\n'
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
     << "spikes, veils        " << s.spikes_removed << ", " << s.veils_removed
     << " removed\n"
     << "triangles            " << s.triangles << '\n';
  if (s.candidates > 0)
    os << "manifold: candidates " << s.candidates << ", refused " << s.refused_edge
       << " (edge) " << s.refused_overlap << " (overlap) " << s.refused_orientation
       << " (orientation), removed " << s.removed_extra_fans
       << " (extra fans, widened holes) " << s.removed_slivers << " (slivers)\n"
       << "holes filled         " << s.holes_filled << " (" << s.hole_triangles
       << " triangles), " << s.boundary_loops << " boundary loops left, "
       << s.edges_flipped << " edges flipped\n"
       << "components           " << s.components << " (" << s.closed_components
       << " closed)\n";
  return (os);
}
} // namespace pcl
