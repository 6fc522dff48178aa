/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 */

#include "triangle_fan.h"

#include <pcl/common/eigen.h>

#include <algorithm>
#include <limits>

namespace {
constexpr float two_pi = static_cast<float> (2.0 * M_PI);
/** A neighbour closer to the centre than this fraction of the fan's radius counts as
 * coincident. */
constexpr float coincident_ratio = 1e-4f;
/** A vertex angle below this (radians) spans no area: its triangle is not emitted. */
constexpr float degenerate_angle = 1e-5f;

/** atan2 by a minimax polynomial on [0, 1] (error below 1e-5 rad): ordering a fan needs
 * many and no more precision than that. */
inline float
fastAtan2 (float y, float x)
{
  const float ax = std::abs (x), ay = std::abs (y);
  const float big = std::max (ax, ay);
  if (big == 0.0f)
    return (0.0f);
  const float t = std::min (ax, ay) / big;
  const float t2 = t * t;
  float a =
      t * (0.99997726f +
           t2 * (-0.33262347f +
                 t2 * (0.19354346f +
                       t2 * (-0.11643287f + t2 * (0.05265332f + t2 * -0.01172120f)))));
  if (ay > ax)
    a = static_cast<float> (M_PI / 2.0) - a;
  if (x < 0.0f)
    a = static_cast<float> (M_PI) - a;
  return (y < 0.0f ? -a : a);
}
} // namespace

void
pcl::fan_mesh::TriangleFan::setPlane (const Eigen::Vector3f& normal)
{
  normal_ = normal.normalized();
  // Any unit vector orthogonal to the normal; the least aligned axis keeps it well
  // conditioned.
  Eigen::Index axis;
  normal_.cwiseAbs().minCoeff (&axis);
  axis_u_ = normal_.cross (Eigen::Vector3f::Unit (axis)).normalized();
  axis_v_ = normal_.cross (axis_u_);
}

bool
pcl::fan_mesh::TriangleFan::projectedAngle (const Eigen::Vector3f& offset,
                                            bool limit_elevation,
                                            float& angle) const
{
  const Eigen::Vector2f on_plane = planar (offset);
  const float planar_sqr = on_plane.squaredNorm();
  if (!(planar_sqr > 1e-10f * offset.squaredNorm()))
    return (false);
  if (limit_elevation && elevation_limited_) {
    const float height = offset.dot (normal_);
    const float limit = max_elevation_tangent_;
    if (height * height > limit * limit * planar_sqr)
      return (false);
  }
  angle = fastAtan2 (on_plane.y(), on_plane.x());
  return (true);
}

void
pcl::fan_mesh::TriangleFan::orderByAngle()
{
  for (Member& member : ring_) {
    const Eigen::Vector2f on_plane = planar (member.offset);
    member.angle = fastAtan2 (on_plane.y(), on_plane.x());
  }
  std::sort (ring_.begin(), ring_.end(), [] (const Member& a, const Member& b) {
    return (a.angle < b.angle || (a.angle == b.angle && a.index < b.index));
  });
  emit_.clear();
}

bool
pcl::fan_mesh::TriangleFan::organizeNeighbors (const std::vector<Neighbor>& neighbors,
                                               std::size_t k)
{
  ring_.clear();
  emit_.clear();
  k = std::min (k, neighbors.size());
  float radius_sqr = 0.0f;
  for (std::size_t i = 0; i < k; ++i)
    radius_sqr = std::max (radius_sqr, neighbors[i].sqr_distance);
  coincident_sqr_distance_ = radius_sqr * coincident_ratio * coincident_ratio;

  // Covariance of the centre (offset 0) and its neighbours, in coordinates relative to
  // the centre.
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  Eigen::Matrix3f second_moment = Eigen::Matrix3f::Zero();
  std::size_t count = 1;
  for (std::size_t i = 0; i < k; ++i) {
    if (!(neighbors[i].sqr_distance > coincident_sqr_distance_))
      continue;
    sum += neighbors[i].offset;
    second_moment.noalias() += neighbors[i].offset * neighbors[i].offset.transpose();
    ++count;
  }
  if (count < 3)
    return (false);
  const Eigen::Vector3f mean = sum / static_cast<float> (count);
  const Eigen::Matrix3f covariance =
      second_moment / static_cast<float> (count) - mean * mean.transpose();
  covariance_ = covariance;
  float smallest;
  Eigen::Vector3f normal;
  pcl::eigen33 (covariance, smallest, normal);
  setPlane (normal);

  for (std::size_t i = 0; i < k; ++i) {
    float angle;
    if (neighbors[i].sqr_distance > coincident_sqr_distance_ &&
        projectedAngle (neighbors[i].offset, false, angle))
      ring_.push_back ({neighbors[i].index, neighbors[i].offset, angle});
  }
  orderByAngle();
  return (ring_.size() >= 2);
}

bool
pcl::fan_mesh::TriangleFan::remeshWithinFan()
{
  bool dropped = false;
  while (ring_.size() > 3) {
    const std::size_t n = ring_.size();
    std::size_t drop = n;
    float smallest = parameters_.min_angle;
    for (std::size_t i = 0; i < n; ++i) {
      const float angle = gapAngle (i);
      if (angle >= smallest)
        continue;
      // Dropping ring_[i] merges gaps i-1 and i; dropping ring_[i+1] merges gaps i and
      // i+1.
      const std::size_t first = i, second = (i + 1) % n, before = (i + n - 1) % n;
      // Dropping a neighbour is allowed when the merged angle stays regular or only
      // widens a gap that is open already. Of two allowed options the farther neighbour
      // goes: the nearer one makes the shorter, more regular triangles.
      const float max_angle = parameters_.max_angle;
      const auto allowed = [&] (float outer) {
        return (outer + angle <= max_angle || outer > max_angle);
      };
      const bool drop_first = allowed (gapAngle (before));
      const bool drop_second = allowed (gapAngle (second));
      if (!drop_first && !drop_second)
        continue;
      std::size_t candidate = drop_first ? first : second;
      if (drop_first && drop_second)
        candidate =
            ring_[first].offset.squaredNorm() > ring_[second].offset.squaredNorm()
                ? first
                : second;
      smallest = angle;
      drop = candidate;
    }
    if (drop == n)
      break;
    ring_.erase (ring_.begin() + drop);
    dropped = true;
  }
  if (dropped)
    emit_.clear();
  return (dropped);
}

std::size_t
pcl::fan_mesh::TriangleFan::gapContaining (float angle) const
{
  const auto after = std::upper_bound (
      ring_.begin(), ring_.end(), angle, [] (float a, const Member& m) {
        return (a < m.angle);
      });
  if (after == ring_.begin())
    return (ring_.size() - 1);
  return (static_cast<std::size_t> (after - ring_.begin()) - 1);
}

std::size_t
pcl::fan_mesh::TriangleFan::adjustNeighbors (const std::vector<Neighbor>& candidates,
                                             std::size_t begin)
{
  if (ring_.empty())
    return (0);
  std::size_t inserted = 0;
  if (parameters_.insertion_rule == InsertionRule::regular_split)
    inserted = insertRegularSplits (candidates, begin);
  else {
    // The plane stays while gaps are filled: project the usable candidates once.
    projected_.clear();
    for (std::size_t j = begin; j < candidates.size(); ++j) {
      const Neighbor& candidate = candidates[j];
      float angle;
      if (candidate.sqr_distance > coincident_sqr_distance_ &&
          projectedAngle (candidate.offset, true, angle))
        projected_.push_back ({&candidate, planar (candidate.offset), angle});
    }
    for (std::size_t gap = 0; gap < ring_.size(); ++gap)
      if (gapAngle (gap) > parameters_.max_angle) {
        const std::size_t added = insertEmptyCircle (gap);
        inserted += added;
        gap += added;
      }
  }
  if (inserted > 0)
    emit_.clear();
  return (inserted);
}

std::size_t
pcl::fan_mesh::TriangleFan::insertRegularSplits (
    const std::vector<Neighbor>& candidates, std::size_t begin)
{
  std::size_t inserted = 0;
  for (std::size_t j = begin; j < candidates.size() && hasWideGap(); ++j) {
    const Neighbor& candidate = candidates[j];
    float angle;
    if (!(candidate.sqr_distance > coincident_sqr_distance_) ||
        std::any_of (ring_.begin(),
                     ring_.end(),
                     [&] (const Member& m) { return (m.index == candidate.index); }) ||
        !projectedAngle (candidate.offset, true, angle))
      continue;
    const std::size_t gap = gapContaining (angle);
    const float width = gapAngle (gap);
    if (width <= parameters_.max_angle)
      continue;
    float before = angle - ring_[gap].angle;
    if (before < 0.0f)
      before += two_pi;
    const float after = width - before;
    if (before < parameters_.min_angle || after < parameters_.min_angle)
      continue;
    if (width <= 2.0f * parameters_.max_angle &&
        std::max (before, after) > parameters_.max_angle)
      continue;
    const auto position = std::upper_bound (
        ring_.begin(), ring_.end(), angle, [] (float a, const Member& m) {
          return (a < m.angle);
        });
    ring_.insert (position, {candidate.index, candidate.offset, angle});
    ++inserted;
  }
  return (inserted);
}

std::size_t
pcl::fan_mesh::TriangleFan::insertEmptyCircle (std::size_t gap)
{
  // Work on the plane, the centre at the origin.
  // Angle under which point c sees the segment from the centre to a.
  const auto seen = [] (const Eigen::Vector2f& c, const Eigen::Vector2f& a) {
    const Eigen::Vector2f to_center = -c, to_a = a - c;
    return (fastAtan2 (std::abs (to_center.x() * to_a.y() - to_center.y() * to_a.x()),
                       to_center.dot (to_a)));
  };
  const std::size_t last = (gap + 1) % ring_.size();
  const Eigen::Vector2f end = planar (ring_[last].offset);
  std::size_t inserted = 0;
  for (std::size_t current = gap; inserted < max_gap_insertions_; ++current) {
    const float start_angle = ring_[current].angle;
    float remaining = ring_[(current + 1) % ring_.size()].angle - start_angle;
    if (remaining <= 0.0f)
      remaining += two_pi;
    const Eigen::Vector2f start = planar (ring_[current].offset);
    // The gap's own end closes it when it lies left of the edge (centre, start), i.e.
    // within 180°.
    float best_score =
        remaining < static_cast<float> (M_PI) ? seen (end, start) : -1.0f;
    const ProjectedCandidate* best = nullptr;
    const float open_until =
        std::min (remaining, static_cast<float> (M_PI)) - degenerate_angle;
    for (const ProjectedCandidate& candidate : projected_) {
      float from_start = candidate.angle - start_angle;
      if (from_start < 0.0f)
        from_start += two_pi;
      if (!(from_start > degenerate_angle && from_start < open_until))
        continue;
      const float score = seen (candidate.planar, start);
      if (score > best_score) {
        best_score = score;
        best = &candidate;
      }
    }
    if (!best)
      break;
    const auto position = std::upper_bound (
        ring_.begin(), ring_.end(), best->angle, [] (float a, const Member& m) {
          return (a < m.angle);
        });
    const auto at = ring_.insert (
        position, {best->neighbor->index, best->neighbor->offset, best->angle});
    current = static_cast<std::size_t> (at - ring_.begin()) -
              1; // the loop steps onto the new member
    ++inserted;
  }
  return (inserted);
}

bool
pcl::fan_mesh::TriangleFan::hasWideGap() const
{
  for (std::size_t i = 0; i < ring_.size(); ++i)
    if (gapAngle (i) > parameters_.max_angle)
      return (true);
  return (ring_.size() < 2);
}

bool
pcl::fan_mesh::TriangleFan::rebuildPlane()
{
  if (!parameters_.sharp_edge_rebuild || ring_.size() < 3)
    return (false);
  saved_ring_ = ring_;
  const Eigen::Vector3f saved_normal = normal_;
  Eigen::Matrix3f eigenvectors;
  Eigen::Vector3f eigenvalues;
  pcl::eigen33 (covariance_, eigenvectors, eigenvalues); // increasing eigenvalues
  setPlane (eigenvectors.col (2));
  orderByAngle();
  if (!hasWideGap())
    return (true);
  ring_.swap (saved_ring_);
  setPlane (saved_normal);
  return (false);
}

std::size_t
pcl::fan_mesh::TriangleFan::markBoundary()
{
  const std::size_t n = ring_.size();
  emit_.assign (n, 0);
  std::size_t open = 0;
  for (std::size_t i = 0; i < n && n >= 2; ++i) {
    const float angle = gapAngle (i);
    if (angle > parameters_.max_angle)
      ++open;
    else
      emit_[i] = angle >= degenerate_angle; // max_angle <= pi: never a folded triangle
  }
  return (open);
}

std::size_t
pcl::fan_mesh::TriangleFan::edgesAt (std::size_t i) const
{
  const std::size_t n = ring_.size();
  return (1 + emits (i) + emits ((i + n - 1) % n));
}

std::array<float, 3>
pcl::fan_mesh::TriangleFan::cornerAngles (std::size_t i) const
{
  // On the plane the three angles sum to pi: one atan2 besides the vertex angle.
  const Eigen::Vector3f& a = ring_[i].offset;
  const Eigen::Vector3f& b = ring_[(i + 1) % ring_.size()].offset;
  const Eigen::Vector2f pa = planar (a), pb = planar (b);
  const Eigen::Vector2f to_center = -pa, to_b = pb - pa;
  const float at_center = gapAngle (i);
  const float at_a =
      fastAtan2 (std::abs (to_center.x() * to_b.y() - to_center.y() * to_b.x()),
                 to_center.dot (to_b));
  return {
      at_center, at_a, std::max (0.0f, static_cast<float> (M_PI) - at_center - at_a)};
}
