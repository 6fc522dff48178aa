/*
 * pcl_fan_mesh — pcl::search::UniformGrid: the grid (build, ring search, radius search) and the
 * explicit instantiation for the XYZ point types.
 */

#include <pcl/search/impl/uniform_grid.hpp>
#include <pcl/fan_mesh/k_best.h>
#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>

namespace
{
  using Grid = pcl::search::detail::UniformGridIndex;

  /** \brief No column has ix = INT32_MIN (cells are within ±2^30), so this key marks a free slot. */
  constexpr std::uint64_t empty_key = std::uint64_t (0x80000000u) << 32;

  /** \brief Cells along an axis are kept within ±2^29 of the origin's (the cell side is raised). */
  constexpr double max_cells_per_axis = 536870912.0;

  /** \brief Rings always searched before a query may fall back to visiting all columns by distance;
    * beyond, rings go on while a ring's columns are few against all the grid's (searchRings). */
  constexpr std::int64_t max_ring = 6;

  /** \brief Point-weighted mean points per cell that the automatic cell size aims at: a cell side of
    * about five spacings on a surface, so that the ring of radius 1 holds the K nearest of a k-NN
    * for the reconstruction's and the smoothing's K (8 to 16) nearly always; measured on torus and
    * noisy horse scans, 20-30 % faster queries than a cell of two spacings (6 points). */
  constexpr double target_occupancy = 36.0;

  /** \brief Lower bounds are shrunk by this relative amount: float distance sums may round a
    * point's squared distance below its exact value by a few ulps. */
  constexpr double shrink = 1.0 - 1e-5;

  inline std::uint64_t
  columnKey (std::int64_t ix, std::int64_t iy)
  {
    return ((std::uint64_t (static_cast<std::uint32_t> (ix)) << 32) | static_cast<std::uint32_t> (iy));
  }

  inline std::size_t
  slotOf (std::uint64_t key, int shift)
  {
    return (static_cast<std::size_t> ((key * 0x9E3779B97F4A7C15ull) >> shift));
  }

  /** \brief Origin of an axis with coordinates in [lo, hi] such that x - origin is exact in
    * float for all of them (Sterbenz: exact when origin / 2 ≤ x ≤ 2 origin): the nearer end
    * when the range lies within a factor 2 of it, as UTM-like coordinates do; else 0. */
  inline float
  exactOrigin (float lo, float hi)
  {
    if (lo > 0.0f && hi <= 2.0f * lo)
      return (lo);
    if (hi < 0.0f && lo >= 2.0f * hi)
      return (hi);
    return (0.0f);
  }

  /** \brief Squared float distance bound from a lower bound in cell units. */
  inline float
  sqrBound (double cells, double cell_size)
  {
    const double d = cells * cell_size;
    return (static_cast<float> (d * d * shrink));
  }
} // namespace

///////////////////////////////////////////////////////////////////////////////////////////
void
pcl::search::detail::UniformGridIndex::clear ()
{
  *this = UniformGridIndex ();
}

///////////////////////////////////////////////////////////////////////////////////////////
double
pcl::search::detail::UniformGridIndex::automaticCellSize (const SearchPoints& points) const
{
  // Robust extents (2nd to 98th percentile of a strided sample, huge outliers do not count),
  // the half surface of that box as the area of the surface, spacing = sqrt (area / n); five
  // spacings hold about target_occupancy points of a surface.
  const std::size_t n = points.size ();
  const std::size_t samples = std::min<std::size_t> (n, 2048);
  double extent[3];
  std::vector<float> values (samples);
  for (int a = 0; a < 3; ++a)
  {
    for (std::size_t s = 0; s < samples; ++s)
      values[s] = points[s * n / samples].xyz[a] - origin_[a];
    const std::size_t lo = samples / 50, hi = samples - 1 - samples / 50;
    std::nth_element (values.begin (), values.begin () + lo, values.end ());
    const float low = values[lo];
    std::nth_element (values.begin (), values.begin () + hi, values.end ());
    extent[a] = (static_cast<double> (values[hi]) - low) / 0.96;
  }
  const double area = extent[0] * extent[1] + extent[1] * extent[2] + extent[2] * extent[0];
  const double longest = std::max ({extent[0], extent[1], extent[2]});
  const double spacing = area > 0.0 ? std::sqrt (area / static_cast<double> (n))
                                    : longest / static_cast<double> (n);  // on a line
  return (5.0 * spacing);
}

///////////////////////////////////////////////////////////////////////////////////////////
void
pcl::search::detail::UniformGridIndex::build (const SearchPoints& points,
                                              double cell_size)
{
  clear ();
  if (points.empty ())
    return;
  float lo[3], hi[3];
  for (int a = 0; a < 3; ++a)
    lo[a] = hi[a] = points.front ().xyz[a];
  for (const auto& p : points)
    for (int a = 0; a < 3; ++a)
    {
      lo[a] = std::min (lo[a], p.xyz[a]);
      hi[a] = std::max (hi[a], p.xyz[a]);
    }
  double longest = 0.0;
  for (int a = 0; a < 3; ++a)
  {
    origin_[a] = exactOrigin (lo[a], hi[a]);
    longest = std::max ({longest, std::abs (static_cast<double> (lo[a]) - origin_[a]),
                         std::abs (static_cast<double> (hi[a]) - origin_[a])});
  }
  const bool automatic = !(cell_size > 0.0);
  if (automatic)
    cell_size = automaticCellSize (points);
  // Cells within ±2^29 along each axis, and a usable cell side for degenerate clouds.
  const double smallest = std::max (longest / max_cells_per_axis, 1e-30);
  if (!(cell_size >= smallest) || !std::isfinite (cell_size))
    cell_size = longest > 0.0 ? std::max (smallest, cell_size > 0.0 ? cell_size : longest) : 1.0;
  assignCells (points, cell_size);
  if (!automatic)
    return;
  // The surface estimate is rough (3-D clouds, curved or hidden surfaces): one correction
  // towards the target occupancy, assuming occupancy grows as the square of the cell side.
  const double occupancy = meanOccupancy ();
  if (occupancy < target_occupancy / 2.5 || occupancy > target_occupancy * 2.5)
  {
    const double factor = std::clamp (std::sqrt (target_occupancy / occupancy), 0.25, 4.0);
    const double corrected = std::max (smallest, cell_size * factor);
    if (corrected != cell_size)
      assignCells (points, corrected);
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
double
pcl::search::detail::UniformGridIndex::meanOccupancy () const
{
  double sum = 0.0;
  for (std::size_t c = 0; c < cell_z_.size (); ++c)
  {
    const double count = cell_start_[c + 1] - cell_start_[c];
    sum += count * count;
  }
  return (sum / static_cast<double> (size ()));
}

///////////////////////////////////////////////////////////////////////////////////////////
void
pcl::search::detail::UniformGridIndex::assignCells (const SearchPoints& points,
                                                    double cell_size)
{
  const std::size_t n = points.size ();
  cell_size_ = cell_size;
  inv_cell_size_ = 1.0 / cell_size;
  // Cell of each point, from the exact relative coordinates.
  pcl::fan_mesh::LargeVector<std::int32_t> cell (3 * n);
  for (int a = 0; a < 3; ++a)
  {
    cell_min_[a] = std::numeric_limits<std::int64_t>::max ();
    cell_max_[a] = std::numeric_limits<std::int64_t>::min ();
  }
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a)
    {
      const float relative = points[i].xyz[a] - origin_[a];
      const auto c = static_cast<std::int32_t> (std::floor (relative * inv_cell_size_));
      cell[3 * i + a] = c;
      cell_min_[a] = std::min<std::int64_t> (cell_min_[a], c);
      cell_max_[a] = std::max<std::int64_t> (cell_max_[a], c);
    }

  // Column ids in order of first appearance, through a growing open-addressing table.
  std::vector<std::uint64_t> keys (16, empty_key);
  std::vector<std::uint32_t> ids (16);
  int shift = 60;
  pcl::fan_mesh::LargeVector<std::uint32_t> column_of (n);
  std::vector<std::uint32_t> column_count;
  std::vector<std::uint64_t> column_key;
  for (std::size_t i = 0; i < n; ++i)
  {
    const std::uint64_t key = columnKey (cell[3 * i], cell[3 * i + 1]);
    std::size_t slot = slotOf (key, shift);
    const std::size_t mask = keys.size () - 1;
    while (keys[slot] != key && keys[slot] != empty_key)
      slot = (slot + 1) & mask;
    if (keys[slot] == empty_key)
    {
      keys[slot] = key;
      ids[slot] = static_cast<std::uint32_t> (column_key.size ());
      column_key.push_back (key);
      column_count.push_back (0);
      if (2 * column_key.size () > keys.size ())  // grow: load ≤ 1/2
      {
        keys.assign (2 * keys.size (), empty_key);
        ids.resize (keys.size ());
        --shift;
        for (std::uint32_t id = 0; id < column_key.size (); ++id)
        {
          std::size_t s = slotOf (column_key[id], shift);
          while (keys[s] != empty_key)
            s = (s + 1) & (keys.size () - 1);
          keys[s] = column_key[id];
          ids[s] = id;
        }
        slot = std::numeric_limits<std::size_t>::max ();
      }
    }
    const std::uint32_t id = slot == std::numeric_limits<std::size_t>::max ()
                               ? static_cast<std::uint32_t> (column_key.size () - 1) : ids[slot];
    column_of[i] = id;
    ++column_count[id];
  }
  keys = std::vector<std::uint64_t> ();
  ids = std::vector<std::uint32_t> ();
  columns_ = column_key.size ();

  // Counting sort by column, then by iz within each column (ties: input order).
  std::vector<std::uint32_t> column_start (columns_ + 1, 0);
  for (std::size_t c = 0; c < columns_; ++c)
    column_start[c + 1] = column_start[c] + column_count[c];
  pcl::fan_mesh::LargeVector<std::uint32_t> order (n);
  {
    std::vector<std::uint32_t> next (column_start.begin (), column_start.end () - 1);
    for (std::size_t i = 0; i < n; ++i)
      order[next[column_of[i]]++] = static_cast<std::uint32_t> (i);
  }
  column_of = pcl::fan_mesh::LargeVector<std::uint32_t> ();
  index_.resize (n);
  xyz_.resize (3 * n);
  float* const x = xyz_.data ();
  float* const y = x + n;
  float* const z = y + n;
  cell_z_.clear ();
  cell_start_.clear ();
  std::size_t capacity = 16;
  while (capacity < 2 * columns_)
    capacity *= 2;
  table_.assign (capacity, Column{empty_key, 0, 0});
  hash_shift_ = 64;
  for (std::size_t c = capacity; c > 1; c /= 2)
    --hash_shift_;
  for (std::size_t c = 0; c < columns_; ++c)
  {
    const auto first = order.begin () + column_start[c], last = order.begin () + column_start[c + 1];
    std::stable_sort (first, last, [&] (std::uint32_t a, std::uint32_t b) { return (cell[3 * a + 2] < cell[3 * b + 2]); });
    Column column{column_key[c], static_cast<std::uint32_t> (cell_z_.size ()), 0};
    for (auto it = first; it != last; ++it)
    {
      const std::uint32_t id = static_cast<std::uint32_t> (it - order.begin ());
      const std::int32_t iz = cell[3 * *it + 2];
      if (it == first || iz != cell_z_.back ())
      {
        cell_z_.push_back (iz);
        cell_start_.push_back (id);
      }
      const UniformGridPoint& p = points[*it];
      x[id] = p.xyz[0] - origin_[0];
      y[id] = p.xyz[1] - origin_[1];
      z[id] = p.xyz[2] - origin_[2];
      index_[id] = p.index;
    }
    column.cell_end = static_cast<std::uint32_t> (cell_z_.size ());
    std::size_t slot = slotOf (column.key, hash_shift_);
    while (table_[slot].key != empty_key)
      slot = (slot + 1) & (capacity - 1);
    table_[slot] = column;
  }
  cell_start_.push_back (static_cast<std::uint32_t> (n));
}

///////////////////////////////////////////////////////////////////////////////////////////
const pcl::search::detail::UniformGridIndex::Column*
pcl::search::detail::UniformGridIndex::findColumn (std::int64_t ix, std::int64_t iy) const
{
  if (ix < cell_min_[0] || ix > cell_max_[0] || iy < cell_min_[1] || iy > cell_max_[1])
    return (nullptr);
  const std::uint64_t key = columnKey (ix, iy);
  const std::size_t mask = table_.size () - 1;
  for (std::size_t slot = slotOf (key, hash_shift_);; slot = (slot + 1) & mask)
  {
    if (table_[slot].key == key)
      return (&table_[slot]);
    if (table_[slot].key == empty_key)
      return (nullptr);
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
pcl::search::detail::UniformGridIndex::QueryCell
pcl::search::detail::UniformGridIndex::locate (const float point[3]) const
{
  QueryCell q;
  double largest = 0.0;
  q.far = false;
  for (int a = 0; a < 3; ++a)
  {
    const float relative = point[a] - origin_[a];
    // Clamped far beyond the cells: lower bounds from the clamped position are smaller than
    // the true ones, so they stay valid.
    const double t = std::clamp (static_cast<double> (relative) * inv_cell_size_, -1e15, 1e15);
    const double c = std::floor (t);
    q.cell[a] = static_cast<std::int64_t> (c);
    q.f[a] = t - c;
    largest = std::max (largest, std::abs (t));
    q.far = q.far || q.cell[a] < cell_min_[a] - max_ring || q.cell[a] > cell_max_[a] + max_ring;
  }
  q.slack = 1e-6 + 1e-15 * largest;
  return (q);
}

///////////////////////////////////////////////////////////////////////////////////////////
inline double
pcl::search::detail::UniformGridIndex::gap (std::int64_t d, double f, double slack)
{
  const double g = d > 0 ? static_cast<double> (d) - f : d < 0 ? f - static_cast<double> (d + 1) : 0.0;
  return (std::max (0.0, g - slack));
}

///////////////////////////////////////////////////////////////////////////////////////////
inline void
pcl::search::detail::UniformGridIndex::withinBudget (double f, double budget, std::int64_t limit,
                                                     std::int64_t& lo, std::int64_t& hi)
{
  lo = -limit;
  hi = limit;
  if (budget < static_cast<double> (limit) + 1.0)
  {
    lo = std::max (lo, static_cast<std::int64_t> (std::floor (f - budget)));
    hi = std::min (hi, static_cast<std::int64_t> (std::floor (f + budget)));
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename BestT> inline void
pcl::search::detail::UniformGridIndex::scanRange (std::size_t begin, std::size_t end,
                                                  const float point[3], BestT& best) const
{
  constexpr std::size_t chunk = detail::scan_chunk;
  float d2[chunk];
  float worst = best.worst ();
  for (std::size_t first = begin; first < end; first += chunk)
  {
    const std::ptrdiff_t count = static_cast<std::ptrdiff_t> (std::min (chunk, end - first));
    for (std::uint32_t mask = detail::closerMask (coordinates (0) + first, coordinates (1) + first,
                                                  coordinates (2) + first, point, count, worst, d2);
         mask != 0; mask &= mask - 1)
    {
      const int i = detail::lowestBit (mask);
      if (d2[i] < worst)
        worst = best.insert (d2[i], static_cast<index_t> (first + i));  // an id: see write ()
    }
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename BestT> inline void
pcl::search::detail::UniformGridIndex::scanColumn (const Column& column, std::int64_t iz0,
                                                   std::int64_t iz1, const float point[3],
                                                   BestT& best) const
{
  const std::int32_t* z = cell_z_.data ();
  const std::int32_t* first = z + column.cell_begin;
  const std::int32_t* last = z + column.cell_end;
  if (last - first > 8)
  {
    first = std::lower_bound (first, last, iz0);
    last = std::upper_bound (first, last, iz1);
  }
  else
  {
    while (first < last && *first < iz0)
      ++first;
    const std::int32_t* end = first;
    while (end < last && *end <= iz1)
      ++end;
    last = end;
  }
  if (first < last)
    scanRange (cell_start_[first - z], cell_start_[last - z], point, best);
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename BestT> bool
pcl::search::detail::UniformGridIndex::searchRings (const float point[3], const QueryCell& q,
                                                    BestT& best) const
{
  // Distance (cells) from the query to the nearest face of its own cell.
  double inner = 1.0;
  for (int a = 0; a < 3; ++a)
    inner = std::min ({inner, q.f[a], 1.0 - q.f[a]});
  inner = std::max (0.0, inner - q.slack);
  // Large k (e.g. the reconstruction's far insertion searches, k = 201) needs more rings than a few;
  // rings stay cheaper than visiting all columns while the square of rings covers a quarter of them.
  const auto ring_limit = std::max<std::int64_t> (max_ring, static_cast<std::int64_t> (std::sqrt (columns_ / 4.0) / 2.0));
  for (std::int64_t r = 0; r <= ring_limit; ++r)
  {
    for (std::int64_t dx = -r; dx <= r; ++dx)
    {
      const double gx = gap (dx, q.f[0], q.slack);
      for (std::int64_t dy = -r; dy <= r; ++dy)
      {
        const bool boundary = dx == -r || dx == r || dy == -r || dy == r;
        const double gy = gap (dy, q.f[1], q.slack);
        const float worst = best.worst ();
        const float gxy = sqrBound (std::sqrt (gx * gx + gy * gy), cell_size_);
        if (!(gxy < worst))
          continue;
        std::int64_t lo, hi;
        const double budget = std::sqrt (static_cast<double> (worst - gxy) * inv_cell_size_ * inv_cell_size_) / shrink + q.slack;
        withinBudget (q.f[2], budget, r, lo, hi);
        if (lo > hi || (!boundary && lo > -r && hi < r))
          continue;
        const Column* column = findColumn (q.cell[0] + dx, q.cell[1] + dy);
        if (!column)
          continue;
        if (boundary)
          scanColumn (*column, q.cell[2] + lo, q.cell[2] + hi, point, best);
        else
        {
          if (lo == -r)
            scanColumn (*column, q.cell[2] - r, q.cell[2] - r, point, best);
          if (hi == r)
            scanColumn (*column, q.cell[2] + r, q.cell[2] + r, point, best);
        }
      }
    }
    if (best.worst () <= sqrBound (static_cast<double> (r) + inner, cell_size_))
      return (true);
  }
  return (false);
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename BestT> void
pcl::search::detail::UniformGridIndex::searchAllColumns (const float point[3], const QueryCell& q,
                                                         BestT& best) const
{
  // (squared lower bound, slot) of every column as a min-heap: columns in order of distance.
  std::vector<std::pair<float, std::uint32_t> > heap;
  heap.reserve (columns_);
  for (std::size_t slot = 0; slot < table_.size (); ++slot)
  {
    const Column& column = table_[slot];
    if (column.key == empty_key)
      continue;
    const auto ix = static_cast<std::int32_t> (column.key >> 32);
    const auto iy = static_cast<std::int32_t> (column.key & 0xffffffffu);
    const double gx = gap (ix - q.cell[0], q.f[0], q.slack);
    const double gy = gap (iy - q.cell[1], q.f[1], q.slack);
    const std::int64_t z0 = cell_z_[column.cell_begin] - q.cell[2];
    const std::int64_t z1 = cell_z_[column.cell_end - 1] - q.cell[2];
    const double gz = z0 > 0 ? gap (z0, q.f[2], q.slack) : z1 < 0 ? gap (z1, q.f[2], q.slack) : 0.0;
    heap.emplace_back (sqrBound (std::sqrt (gx * gx + gy * gy + gz * gz), cell_size_),
                       static_cast<std::uint32_t> (slot));
  }
  const auto later = std::greater<std::pair<float, std::uint32_t> > ();
  std::make_heap (heap.begin (), heap.end (), later);
  while (!heap.empty () && heap.front ().first < best.worst ())
  {
    const Column& column = table_[heap.front ().second];
    std::pop_heap (heap.begin (), heap.end (), later);
    heap.pop_back ();
    scanColumn (column, std::numeric_limits<std::int32_t>::min (),
                std::numeric_limits<std::int32_t>::max (), point, best);
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
template <typename BestT> int
pcl::search::detail::UniformGridIndex::nearestKWith (const float point[3], int k, float sqr_bound,
                                                     Indices& k_indices,
                                                     std::vector<float>& k_sqr_distances) const
{
  const float query[3] = {point[0] - origin_[0], point[1] - origin_[1], point[2] - origin_[2]};
  const QueryCell q = locate (point);
  BestT best (k, sqr_bound);
  if (!q.far && searchRings (query, q, best))
    return (best.write (index_.data (), k_indices, k_sqr_distances));
  BestT all (k, sqr_bound);  // a fresh start: searchAllColumns visits every column once
  searchAllColumns (query, q, all);
  const int found = all.write (index_.data (), k_indices, k_sqr_distances);
  if (found < k && sqr_bound == std::numeric_limits<float>::infinity ())
    appendInfinite (query, k, k_indices, k_sqr_distances);
  return (static_cast<int> (k_indices.size ()));
}

///////////////////////////////////////////////////////////////////////////////////////////
void
pcl::search::detail::UniformGridIndex::appendInfinite (const float query[3], int k,
                                                       Indices& k_indices,
                                                       std::vector<float>& k_sqr_distances) const
{
  // Queries so far away that squared distances overflow: the k-best accepts only d2 < inf, but
  // the contract (and FLANN) gives k neighbours; any of those at infinity will do.
  const float *x = coordinates (0), *y = coordinates (1), *z = coordinates (2);
  for (std::size_t id = 0; id < size () && k_indices.size () < static_cast<std::size_t> (k); ++id)
  {
    const float dx = query[0] - x[id], dy = query[1] - y[id], dz = query[2] - z[id];
    const float d2 = dx * dx + dy * dy + dz * dz;
    if (!(d2 < std::numeric_limits<float>::infinity ()))
    {
      k_indices.push_back (index_[id]);
      k_sqr_distances.push_back (d2);
    }
  }
}

///////////////////////////////////////////////////////////////////////////////////////////
int
pcl::search::detail::UniformGridIndex::nearestK (const float point[3], int k, float sqr_bound,
                                                 Indices& k_indices,
                                                 std::vector<float>& k_sqr_distances) const
{
  if (k <= detail::sorted_best_capacity)
    return (nearestKWith<detail::SortedBest> (point, k, sqr_bound, k_indices, k_sqr_distances));
  return (nearestKWith<detail::HeapBest> (point, k, sqr_bound, k_indices, k_sqr_distances));
}

///////////////////////////////////////////////////////////////////////////////////////////
void
pcl::search::detail::UniformGridIndex::collectRadius (const float point[3], float sqr_radius,
                                                      Indices& k_indices,
                                                      std::vector<float>& k_sqr_distances) const
{
  // Collects into the outputs through the k-best interface: insert () appends.
  struct Collector
  {
    const UniformGridIndex& grid;
    float bound;
    Indices& indices;
    std::vector<float>& distances;
    inline float worst () const { return (bound); }
    inline float
    insert (float sqr_distance, index_t id)
    {
      indices.push_back (grid.index_[id]);
      distances.push_back (sqr_distance);
      return (bound);
    }
  } collector{*this, sqr_radius, k_indices, k_sqr_distances};

  const float query[3] = {point[0] - origin_[0], point[1] - origin_[1], point[2] - origin_[2]};
  const QueryCell q = locate (point);
  const double budget = std::sqrt (static_cast<double> (sqr_radius)) * inv_cell_size_ / shrink + q.slack;
  std::int64_t x0, x1, y0, y1;
  constexpr std::int64_t unlimited = std::int64_t (1) << 40;
  withinBudget (q.f[0], std::min (budget, 1e12), unlimited, x0, x1);
  withinBudget (q.f[1], std::min (budget, 1e12), unlimited, y0, y1);
  x0 = std::max (x0, cell_min_[0] - q.cell[0]);
  x1 = std::min (x1, cell_max_[0] - q.cell[0]);
  y0 = std::max (y0, cell_min_[1] - q.cell[1]);
  y1 = std::min (y1, cell_max_[1] - q.cell[1]);
  if (x0 > x1 || y0 > y1)
    return;
  const auto visit = [&] (const Column& column, std::int64_t dx, std::int64_t dy) {
    const double gx = gap (dx, q.f[0], q.slack), gy = gap (dy, q.f[1], q.slack);
    const float gxy = sqrBound (std::sqrt (gx * gx + gy * gy), cell_size_);
    if (!(gxy < sqr_radius))
      return;
    std::int64_t lo, hi;
    const double z_budget = std::sqrt (static_cast<double> (sqr_radius - gxy) * inv_cell_size_ * inv_cell_size_) / shrink + q.slack;
    withinBudget (q.f[2], std::min (z_budget, 1e12), unlimited, lo, hi);
    lo = std::max (lo, std::int64_t (std::numeric_limits<std::int32_t>::min ()) - q.cell[2]);
    hi = std::min (hi, std::int64_t (std::numeric_limits<std::int32_t>::max ()) - q.cell[2]);
    if (lo <= hi)
      scanColumn (column, q.cell[2] + lo, q.cell[2] + hi, query, collector);
  };
  if (static_cast<double> (x1 - x0 + 1) * static_cast<double> (y1 - y0 + 1) <= static_cast<double> (columns_))
  {
    for (std::int64_t dx = x0; dx <= x1; ++dx)
      for (std::int64_t dy = y0; dy <= y1; ++dy)
        if (const Column* column = findColumn (q.cell[0] + dx, q.cell[1] + dy))
          visit (*column, dx, dy);
    return;
  }
  for (const Column& column : table_)  // the ball covers more columns than there are
    if (column.key != empty_key)
      visit (column, static_cast<std::int32_t> (column.key >> 32) - q.cell[0],
             static_cast<std::int32_t> (column.key & 0xffffffffu) - q.cell[1]);
}

PCL_INSTANTIATE(UniformGrid, PCL_XYZ_POINT_TYPES)
