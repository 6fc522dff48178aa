/*
 * pcl_fan_mesh — Fan-Meshes surface reconstruction for PCL.
 * SPDX-License-Identifier: BSD-3-Clause
 *
 * HeapBest: the k best candidates for k above SortedBest's capacity.
 */

#include <pcl/fan_mesh/k_best.h>

float
pcl::search::detail::HeapBest::insert (float sqr_distance, index_t id)
{
  if (static_cast<int> (heap_.size()) == k_) {
    std::pop_heap (heap_.begin(), heap_.end());
    heap_.pop_back();
  }
  heap_.emplace_back (sqr_distance, id);
  std::push_heap (heap_.begin(), heap_.end());
  return (worst());
}

void
pcl::search::detail::HeapBest::insertUnique (float sqr_distance, index_t id)
{
  if (std::none_of (heap_.cbegin(), heap_.cend(), [id] (const auto& e) {
        return (e.second == id);
      }))
    insert (sqr_distance, id);
}

int
pcl::search::detail::HeapBest::write (const index_t* id_to_index,
                                      Indices& k_indices,
                                      std::vector<float>& k_sqr_distances)
{
  std::sort_heap (heap_.begin(), heap_.end());
  k_indices.resize (heap_.size());
  k_sqr_distances.resize (heap_.size());
  for (std::size_t i = 0; i < heap_.size(); ++i) {
    k_sqr_distances[i] = heap_[i].first;
    k_indices[i] = id_to_index ? id_to_index[heap_[i].second] : heap_[i].second;
  }
  return (static_cast<int> (heap_.size()));
}
