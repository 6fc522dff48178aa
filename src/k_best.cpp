/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * BufferedBest: the k best candidates for k above SortedBest's capacity.
 */

#include <pcl/fan_mesh/k_best.h>

void
pcl::search::detail::BufferedBest::cut()
{
  if (kept_.size() <= k_)
    return;
  std::nth_element (kept_.begin(), kept_.begin() + (k_ - 1), kept_.end());
  kept_.resize (k_);
  worst_ = std::min (worst_, distanceOf (kept_.back()));
}

void
pcl::search::detail::BufferedBest::insertUnique (float sqr_distance, index_t id)
{
  if (std::none_of (kept_.cbegin(), kept_.cend(), [id] (std::uint64_t key) {
        return (idOf (key) == id);
      }))
    insert (sqr_distance, id);
}

int
pcl::search::detail::BufferedBest::write (const index_t* id_to_index,
                                          Indices& k_indices,
                                          std::vector<float>& k_sqr_distances)
{
  cut();
  std::sort (kept_.begin(), kept_.end());
  k_indices.resize (kept_.size());
  k_sqr_distances.resize (kept_.size());
  for (std::size_t i = 0; i < kept_.size(); ++i) {
    k_sqr_distances[i] = distanceOf (kept_[i]);
    const index_t id = idOf (kept_[i]);
    k_indices[i] = id_to_index ? id_to_index[id] : id;
  }
  return (static_cast<int> (kept_.size()));
}
