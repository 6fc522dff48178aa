/*
 * Mesh quality metrics, the C++ twin of tools/eval_mesh.py.
 */
#include "mesh_metrics.h"

#include <pcl/io/ply_io.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <numeric>
#include <random>

namespace fan_mesh_tools {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity ();
constexpr double kPi = 3.14159265358979323846;
constexpr std::uint64_t kEmptyKey = ~std::uint64_t (0);
constexpr int kKeyBits = 21;  // bits per axis of a cell key

using Index3 = Eigen::Array<std::int64_t, 3, 1>;

Eigen::Vector3d
vertex (const std::vector<Eigen::Vector3f>& v, std::uint32_t i)
{
  return v[i].cast<double> ();
}

double
triangleArea (const std::vector<Eigen::Vector3f>& v, const Triangle& t)
{
  const Eigen::Vector3d a = vertex (v, t[0]);
  return 0.5 * (vertex (v, t[1]) - a).cross (vertex (v, t[2]) - a).norm ();
}

double
segmentDistanceSquared (const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm ();
  const double t = len2 > 0.0 ? std::clamp ((p - a).dot (ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).squaredNorm ();
}

/** Closest-point regions of Ericson, Real-Time Collision Detection, 5.1.5; degenerate triangles fall
  * back to their edges. */
double
pointTriangleDistanceSquared (const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  if (ab.cross (ac).squaredNorm () <= 0.0)
    return std::min ({segmentDistanceSquared (p, a, b), segmentDistanceSquared (p, b, c),
                      segmentDistanceSquared (p, a, c)});
  const double d1 = ab.dot (ap), d2 = ac.dot (ap);
  if (d1 <= 0.0 && d2 <= 0.0)
    return ap.squaredNorm ();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot (bp), d4 = ac.dot (bp);
  if (d3 >= 0.0 && d4 <= d3)
    return bp.squaredNorm ();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
    return (ap - (d1 / (d1 - d3)) * ab).squaredNorm ();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot (cp), d6 = ac.dot (cp);
  if (d6 >= 0.0 && d5 <= d6)
    return cp.squaredNorm ();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
    return (ap - (d2 / (d2 - d6)) * ac).squaredNorm ();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return (bp - ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b)).squaredNorm ();
  const double denom = va + vb + vc;
  if (!(denom > 0.0))
    return std::min ({segmentDistanceSquared (p, a, b), segmentDistanceSquared (p, b, c),
                      segmentDistanceSquared (p, a, c)});
  return (ap - (vb / denom) * ab - (vc / denom) * ac).squaredNorm ();
}

double
distanceSquared (const Eigen::Vector3d& p, const std::vector<Eigen::Vector3f>& v, const Triangle& t)
{
  return pointTriangleDistanceSquared (p, vertex (v, t[0]), vertex (v, t[1]), vertex (v, t[2]));
}

std::uint64_t
packKey (const Index3& c)
{
  return static_cast<std::uint64_t> (c.x ()) | (static_cast<std::uint64_t> (c.y ()) << kKeyBits) |
         (static_cast<std::uint64_t> (c.z ()) << (2 * kKeyBits));
}

Index3
unpackKey (std::uint64_t key)
{
  const std::uint64_t m = (std::uint64_t (1) << kKeyBits) - 1;
  return Index3 (key & m, (key >> kKeyBits) & m, key >> (2 * kKeyBits));
}

std::uint64_t
hashKey (std::uint64_t key)
{
  key ^= key >> 31;
  key *= 0x9E3779B97F4A7C15ull;
  return key ^ (key >> 29);
}

/** Slot of key in an open-addressing table (capacity a power of two), inserted when absent. */
std::size_t
insertKey (std::vector<std::uint64_t>& keys, std::uint64_t key, bool& inserted)
{
  const std::uint64_t mask = keys.size () - 1;
  std::uint64_t slot = hashKey (key) & mask;
  while (keys[slot] != key && keys[slot] != kEmptyKey)
    slot = (slot + 1) & mask;
  inserted = keys[slot] == kEmptyKey;
  keys[slot] = key;
  return static_cast<std::size_t> (slot);
}

/** Doubles the capacity of a table, keeping keys and counts. */
void
growTable (std::vector<std::uint64_t>& keys, std::vector<std::uint32_t>& counts)
{
  std::vector<std::uint64_t> old_keys (2 * keys.size (), kEmptyKey);
  std::vector<std::uint32_t> old_counts (2 * keys.size (), 0);
  old_keys.swap (keys);
  old_counts.swap (counts);
  bool inserted;
  for (std::size_t i = 0; i < old_keys.size (); ++i)
    if (old_keys[i] != kEmptyKey)
      counts[insertKey (keys, old_keys[i], inserted)] = old_counts[i];
}

/** A uniform grid whose occupied cells hold ranges of items (triangles or points), found through an
  * open-addressing table of cell keys at most half full. */
struct BucketGrid {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero ();
  double cell = 1.0;
  Index3 count = Index3::Zero ();
  std::vector<std::uint64_t> keys;        ///< table slots, kEmptyKey when free
  std::vector<std::uint32_t> begin, end;  ///< per slot: its range in items
  std::vector<std::uint32_t> items;

  BucketGrid () = default;

  BucketGrid (const Eigen::AlignedBox3d& box, double cell_size)
  : origin (box.min ()), cell (cell_size)
  , count ((box.diagonal () / cell_size).array ().floor ().cast<std::int64_t> () + 1)
  {}

  Index3
  cellOf (const Eigen::Vector3d& p) const
  {
    return ((p - origin) / cell).array ().floor ().cast<std::int64_t> ().max (0).min (count - 1);
  }

  std::int64_t
  slotOf (std::uint64_t key) const
  {
    const std::uint64_t mask = keys.size () - 1;
    for (std::uint64_t slot = hashKey (key) & mask;; slot = (slot + 1) & mask) {
      if (keys[slot] == key)
        return static_cast<std::int64_t> (slot);
      if (keys[slot] == kEmptyKey)
        return -1;
    }
  }

  /** Squared distance of p to the box of cell c. */
  double
  gapSquared (const Index3& c, const Eigen::Vector3d& p) const
  {
    const Eigen::Array3d lo = origin.array () + cell * c.cast<double> ();
    return (lo - p.array ()).max (p.array () - lo - cell).max (0.0).matrix ().squaredNorm ();
  }

  /** for_each (visit) calls visit (key, item) for every registration of an item in a cell; it is
    * run twice (count, then fill). The table starts with room for about expected_cells. */
  template <typename ForEach> void
  fill (ForEach for_each, std::size_t expected_cells)
  {
    std::size_t capacity = 1024;
    while (capacity < 2 * expected_cells)
      capacity *= 2;
    keys.assign (capacity, kEmptyKey);
    std::vector<std::uint32_t> counts (keys.size (), 0);
    std::size_t used = 0;
    bool inserted;
    for_each ([&] (std::uint64_t key, std::uint32_t) {
      ++counts[insertKey (keys, key, inserted)];
      if (inserted && 2 * ++used > keys.size ())
        growTable (keys, counts);
    });
    begin.assign (keys.size (), 0);
    std::uint32_t offset = 0;
    for (std::size_t slot = 0; slot < keys.size (); ++slot) {
      begin[slot] = offset;
      offset += counts[slot];
    }
    end = begin;
    items.resize (offset);
    for_each ([this] (std::uint64_t key, std::uint32_t item) { items[end[slotOf (key)]++] = item; });
  }
};

/** Cells of grid g at Chebyshev index distance r from cell c. */
template <typename Visit> void
forEachRingCell (const BucketGrid& g, const Index3& c, std::int64_t r, Visit visit)
{
  const Index3 lo = (c - r).max (0), hi = (c + r).min (g.count - 1);
  for (std::int64_t x = lo.x (); x <= hi.x (); ++x)
    for (std::int64_t y = lo.y (); y <= hi.y (); ++y) {
      if (std::abs (x - c.x ()) == r || std::abs (y - c.y ()) == r) {
        for (std::int64_t z = lo.z (); z <= hi.z (); ++z)
          visit (Index3 (x, y, z));
        continue;
      }
      for (const std::int64_t z : {c.z () - r, c.z () + r})
        if (z >= 0 && z < g.count.z ())
          visit (Index3 (x, y, z));
    }
}

/** Nearest-item search over rings of cells around p; visit (slot, best_squared) lowers
  * best_squared with the items of a table slot (-1: empty cell). True when the result is final,
  * false when rings beyond max_ring would be needed. */
template <typename Visit> bool
ringSearch (const BucketGrid& g, const Eigen::Vector3d& p, std::int64_t max_ring,
            double& best_squared, Visit visit)
{
  const Eigen::Array3d f = ((p - g.origin) / g.cell).array ().max (-1e15).min (1e15);
  const Index3 c = f.floor ().cast<std::int64_t> ();
  // Cells in ring r lie at least (r - 1) cells + margin away from p.
  const double margin = (f - c.cast<double> ()).min (c.cast<double> () + 1.0 - f).minCoeff () * g.cell;
  const std::int64_t first = (-c).max (c - (g.count - 1)).max (0).maxCoeff ();
  const std::int64_t last = c.max (g.count - 1 - c).maxCoeff ();
  for (std::int64_t r = first; r <= last; ++r) {
    const double bound = r == 0 ? 0.0 : static_cast<double> (r - 1) * g.cell + margin;
    if (bound * bound > best_squared)
      return true;
    if (r > max_ring)
      return false;
    forEachRingCell (g, c, r, [&] (const Index3& k) {
      if (g.gapSquared (k, p) <= best_squared)
        visit (g.slotOf (packKey (k)), best_squared);
    });
  }
  return true;
}

/** The occupied cells of a grid by distance: a k-d tree of their centres. */
struct CellTree {
  pcl::search::KdTree<pcl::PointXYZ> tree;
  std::vector<std::uint32_t> slots;  ///< table slot of each centre

  explicit CellTree (const BucketGrid& g)
  {
    auto centres = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
    for (std::size_t s = 0; s < g.keys.size (); ++s)
      if (g.keys[s] != kEmptyKey) {
        const Eigen::Vector3d c = g.origin + g.cell * (unpackKey (g.keys[s]).cast<double> () + 0.5).matrix ();
        centres->push_back (pcl::PointXYZ (static_cast<float> (c.x ()), static_cast<float> (c.y ()),
                                           static_cast<float> (c.z ())));
        slots.push_back (static_cast<std::uint32_t> (s));
      }
    tree.setInputCloud (centres);
  }
};

/** The search for queries that the rings left open (far from every item): the two nearest occupied
  * cells, then every cell whose centre lies within the best distance + half a cell diagonal (+ the
  * float slack of the tree), nearest first. Returns the final best distance. */
template <typename Visit> double
farSearch (const BucketGrid& g, const CellTree& cells, const Eigen::Vector3d& p, double best_squared,
           Visit visit)
{
  const pcl::PointXYZ q (static_cast<float> (p.x ()), static_cast<float> (p.y ()),
                         static_cast<float> (p.z ()));
  pcl::Indices found;
  std::vector<float> found_squared;
  cells.tree.nearestKSearch (q, 2, found, found_squared);
  for (const auto i : found)
    visit (cells.slots[i], best_squared);
  const double half_diagonal = 0.5 * std::sqrt (3.0) * g.cell;
  const double slack = 1e-4 * g.cell + 1e-5 * (std::sqrt (best_squared) + p.norm () + g.origin.norm ());
  cells.tree.radiusSearch (q, std::sqrt (best_squared) + half_diagonal + slack, found, found_squared);
  for (std::size_t i = 0; i < found.size (); ++i) {
    if (std::sqrt (found_squared[i]) - half_diagonal - slack > std::sqrt (best_squared))
      break;
    const std::uint32_t slot = cells.slots[found[i]];
    if (g.gapSquared (unpackKey (g.keys[slot]), p) <= best_squared)
      visit (slot, best_squared);
  }
  return std::sqrt (best_squared);
}

/** Keys of the cells of a triangle: those of its bounding box that its plane crosses (all of the
  * box when the triangle is too thin for a reliable normal). */
template <typename Visitor> void
forEachTriangleCell (const BucketGrid& g, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                     const Eigen::Vector3d& c, Visitor visit)
{
  const Index3 lo = g.cellOf (a.cwiseMin (b).cwiseMin (c)), hi = g.cellOf (a.cwiseMax (b).cwiseMax (c));
  const Eigen::Vector3d n = (b - a).cross (c - a);
  const double longest2 = std::max ({(b - a).squaredNorm (), (c - b).squaredNorm (), (a - c).squaredNorm ()});
  const bool use_plane = n.norm () > 1e-6 * longest2;
  const double slack = n.cwiseAbs ().sum () * g.cell * (0.5 + 1e-6);
  for (std::int64_t z = lo.z (); z <= hi.z (); ++z)
    for (std::int64_t y = lo.y (); y <= hi.y (); ++y)
      for (std::int64_t x = lo.x (); x <= hi.x (); ++x) {
        const Eigen::Vector3d centre = g.origin + g.cell * Eigen::Vector3d (x + 0.5, y + 0.5, z + 0.5);
        if (!use_plane || std::abs (n.dot (centre - a)) <= slack)
          visit (packKey (Index3 (x, y, z)));
      }
}

/** A numeric field of a PCLPointCloud2 point, whatever its type (PLY vertices may be double). */
float
readField (const std::uint8_t* point, const pcl::PCLPointField& field)
{
  const auto get = [point, &field] (auto value) {
    std::memcpy (&value, point + field.offset, sizeof (value));
    return static_cast<float> (value);
  };
  switch (field.datatype) {
  case pcl::PCLPointField::FLOAT64: return get (double ());
  case pcl::PCLPointField::INT8: return get (std::int8_t ());
  case pcl::PCLPointField::UINT8: return get (std::uint8_t ());
  case pcl::PCLPointField::INT16: return get (std::int16_t ());
  case pcl::PCLPointField::UINT16: return get (std::uint16_t ());
  case pcl::PCLPointField::INT32: return get (std::int32_t ());
  case pcl::PCLPointField::UINT32: return get (std::uint32_t ());
  default: return get (float ());
  }
}

/** Cell width: the median of the triangles' mean edge lengths, widened while their bounding boxes
  * would span more than 32 cells per triangle on average (a few huge triangles among small ones). */
double
chooseCellSize (const std::vector<Eigen::Vector3f>& v, const std::vector<Triangle>& triangles,
                double extent)
{
  std::vector<float> edge (triangles.size ());
  std::vector<Eigen::Vector3f> size (triangles.size ());
  for (std::size_t i = 0; i < triangles.size (); ++i) {
    const Eigen::Vector3f &a = v[triangles[i][0]], &b = v[triangles[i][1]], &c = v[triangles[i][2]];
    edge[i] = ((b - a).norm () + (c - b).norm () + (a - c).norm ()) / 3.0f;
    size[i] = a.cwiseMax (b).cwiseMax (c) - a.cwiseMin (b).cwiseMin (c);
  }
  std::nth_element (edge.begin (), edge.begin () + edge.size () / 2, edge.end ());
  double cell = std::max<double> (edge[edge.size () / 2], extent / (1 << 20));
  if (!(cell > 0.0))
    return 1.0;
  for (;; cell *= 1.5) {
    double spanned = 0.0;  // expected cells of the bounding boxes
    for (const auto& s : size)
      spanned += (s.x () / cell + 1.0) * (s.y () / cell + 1.0) * (s.z () / cell + 1.0);
    if (spanned <= 32.0 * triangles.size ())
      return cell;
  }
}

/** numpy.percentile (linear interpolation) of values, which it reorders. */
double
percentile (std::vector<double>& values, double q)
{
  if (values.empty ())
    return kInf;
  const double pos = q / 100.0 * static_cast<double> (values.size () - 1);
  const std::size_t lo = static_cast<std::size_t> (std::floor (pos));
  std::nth_element (values.begin (), values.begin () + lo, values.end ());
  const double v_lo = values[lo];
  if (lo + 1 >= values.size ())
    return v_lo;
  const double v_hi = *std::min_element (values.begin () + lo + 1, values.end ());
  return v_lo + (v_hi - v_lo) * (pos - static_cast<double> (lo));
}

double
sequentialMean (const std::vector<double>& values)
{
  double sum = 0.0;
  for (const double v : values)
    sum += v;
  return values.empty () ? kInf : sum / static_cast<double> (values.size ());
}

/** numpy angle of triangle corner p (in degrees), with eval_mesh.py's 1e-300 guard. */
double
cornerAngle (const Eigen::Vector3d& p, const Eigen::Vector3d& q, const Eigen::Vector3d& r)
{
  const Eigen::Vector3d u = q - p, w = r - p;
  const double c = u.dot (w) / (u.norm () * w.norm () + 1e-300);
  return std::acos (std::clamp (c, -1.0, 1.0)) * (180.0 / kPi);
}

Triangle
sortedKey (const Triangle& t)
{
  Triangle k = t;
  std::sort (k.begin (), k.end ());
  return k;
}

/** The points in a grid of the given cell size, filled in cell order. */
BucketGrid
bucketPoints (const std::vector<Eigen::Vector3f>& points, const Eigen::AlignedBox3d& box, double cell)
{
  BucketGrid g (box, cell);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed (points.size ());
  for (std::uint32_t i = 0; i < points.size (); ++i)
    keyed[i] = {packKey (g.cellOf (points[i].cast<double> ())), i};
  std::sort (keyed.begin (), keyed.end ());
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < keyed.size (); ++i)
    distinct += (i == 0 || keyed[i].first != keyed[i - 1].first) ? 1 : 0;
  g.fill ([&keyed] (auto visit) {
    for (const auto& [key, i] : keyed)
      visit (key, i);
  }, distinct);
  return g;
}

/** Grid of the points with 4 to 32 points per occupied cell where possible; starts from the
  * spacing of a surface, about extent / sqrt (n). */
BucketGrid
spacingGrid (const std::vector<Eigen::Vector3f>& points)
{
  Eigen::AlignedBox3d box;
  for (const auto& p : points)
    box.extend (p.cast<double> ());
  const double extent = box.diagonal ().maxCoeff (), min_cell = extent / (1 << 20);
  double cell = std::max (4.0 * extent / std::sqrt (static_cast<double> (points.size ())), min_cell);
  if (!(cell > 0.0))
    cell = 1.0;  // all points equal
  BucketGrid g = bucketPoints (points, box, cell);
  int direction = 0;
  for (int i = 0; i < 12; ++i) {
    const auto occupied = std::count_if (g.keys.begin (), g.keys.end (),
                                         [] (std::uint64_t k) { return k != kEmptyKey; });
    const double per_cell = static_cast<double> (points.size ()) / occupied;
    if (per_cell < 4.0 && direction >= 0)
      direction = 1, cell *= 2.0;
    else if (per_cell > 32.0 && direction <= 0 && cell > 2.0 * min_cell)
      direction = -1, cell *= 0.5;
    else
      break;
    g = bucketPoints (points, box, cell);
  }
  return g;
}

/** Lengths of the runs of equal (first, rest) keys produced by emit (sink), which is called twice: a
  * counting sort by first (a vertex index below n), then a sort of the few rests under each. */
template <typename Emit, typename Run> void
countRuns (std::size_t n, Emit emit, Run run)
{
  std::vector<std::uint32_t> start (n + 1, 0);
  emit ([&start] (std::uint32_t first, std::uint64_t) { ++start[first + 1]; });
  std::partial_sum (start.begin (), start.end (), start.begin ());
  std::vector<std::uint64_t> rest (start[n]);
  std::vector<std::uint32_t> cursor (start.begin (), start.end () - 1);
  emit ([&] (std::uint32_t first, std::uint64_t r) { rest[cursor[first]++] = r; });
  for (std::size_t v = 0; v < n; ++v) {
    std::sort (rest.begin () + start[v], rest.begin () + start[v + 1]);
    for (std::uint32_t i = start[v], j; i < start[v + 1]; i = j) {
      for (j = i + 1; j < start[v + 1] && rest[j] == rest[i]; ++j) {}
      run (j - i);
    }
  }
}

/** Duplicates (same vertex set), degenerate triangles (a repeated vertex index) and the edges: how
  * many, and the share used once (boundary) and more than twice (non-manifold). */
void
countTopology (const std::vector<Triangle>& triangles, MeshQuality& q)
{
  std::uint32_t n = 0;
  for (const auto& t : triangles) {
    n = std::max ({n, t[0] + 1, t[1] + 1, t[2] + 1});
    q.degenerate_triangles += (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) ? 1 : 0;
  }
  countRuns (n, [&triangles] (auto sink) {
    for (const auto& t : triangles) {
      const Triangle k = sortedKey (t);
      sink (k[0], (static_cast<std::uint64_t> (k[1]) << 32) | k[2]);
    }
  }, [&q] (std::uint32_t run) { q.duplicate_triangles += run - 1; });
  std::size_t boundary = 0, nonmanifold = 0;
  countRuns (n, [&triangles] (auto sink) {
    for (const auto& t : triangles) {
      const Triangle k = sortedKey (t);
      sink (k[0], k[1]), sink (k[1], k[2]), sink (k[0], k[2]);
    }
  }, [&] (std::uint32_t run) {
    ++q.edges;
    boundary += run == 1 ? 1 : 0;
    nonmanifold += run > 2 ? 1 : 0;
  });
  q.boundary_edge_pct = 100.0 * boundary / q.edges;
  q.nonmanifold_edge_pct = 100.0 * nonmanifold / q.edges;
}

/** Regular share, median of the smallest angles, and total area. */
void
measureAngles (const TriangleSoup& mesh, MeshQuality& q)
{
  const long long n = static_cast<long long> (mesh.triangles.size ());
  std::vector<double> min_angle (n), area (n);
  std::vector<unsigned char> regular (n);
#pragma omp parallel for schedule(static)
  for (long long i = 0; i < n; ++i) {
    const Triangle& t = mesh.triangles[i];
    const Eigen::Vector3d a = vertex (mesh.vertices, t[0]), b = vertex (mesh.vertices, t[1]),
                          c = vertex (mesh.vertices, t[2]);
    const double angles[3] = {cornerAngle (a, b, c), cornerAngle (b, c, a), cornerAngle (c, a, b)};
    const auto [lo, hi] = std::minmax ({angles[0], angles[1], angles[2]});
    regular[i] = (lo >= 30.0 && hi <= 135.0) ? 1 : 0;
    min_angle[i] = lo;
    area[i] = 0.5 * (b - a).cross (c - a).norm ();
  }
  std::size_t regular_count = 0;
  for (long long i = 0; i < n; ++i) {
    regular_count += regular[i];
    q.area += area[i];
  }
  q.regular_pct = 100.0 * regular_count / n;
  q.min_angle_median_deg = percentile (min_angle, 50.0);
}

/** eval_mesh.py's figures for a reconstruction without triangles. */
void
setNothingReconstructed (MeshQuality& q)
{
  q.coverage_005h_pct = q.coverage_01h_pct = q.coverage_025h_pct = 0.0;
  q.accuracy_mean_h = q.accuracy_p99_h = q.accuracy_max_h = q.completeness_p99_h = kInf;
}

/** Accuracy (recon samples to truth) and coverage / completeness (truth samples to recon), in h. */
void
fillSampleFigures (std::vector<double>& accuracy, std::vector<double>& completeness, MeshQuality& q)
{
  q.accuracy_mean_h = sequentialMean (accuracy);
  q.accuracy_max_h = accuracy.empty () ? kInf : *std::max_element (accuracy.begin (), accuracy.end ());
  q.accuracy_p99_h = percentile (accuracy, 99.0);
  const auto share = [&] (double t) {
    const auto hits = std::count_if (completeness.begin (), completeness.end (),
                                     [t] (double d) { return d <= t; });
    return completeness.empty () ? 0.0 : 100.0 * hits / completeness.size ();
  };
  q.coverage_005h_pct = share (0.05);
  q.coverage_01h_pct = share (0.1);
  q.coverage_025h_pct = share (0.25);
  q.completeness_p99_h = percentile (completeness, 99.0);
}

/** Distances of points to a triangle set, in units of h. */
std::vector<double>
distancesInH (const TriangleDistance& surface, const std::vector<Eigen::Vector3f>& points, double h)
{
  const long long n = static_cast<long long> (points.size ());
  std::vector<double> d (points.size ());
#pragma omp parallel for schedule(dynamic, 256)
  for (long long i = 0; i < n; ++i)
    d[i] = surface.distance (points[i]) / h;
  return d;
}

} // namespace

TriangleSoup
toTriangleSoup (const pcl::PolygonMesh& mesh)
{
  TriangleSoup soup;
  const pcl::PCLPointCloud2& c = mesh.cloud;
  const pcl::PCLPointField* xyz[3] = {nullptr, nullptr, nullptr};
  for (const auto& f : c.fields)
    for (int a = 0; a < 3; ++a)
      if (f.name == std::string (1, static_cast<char> ('x' + a)))
        xyz[a] = &f;
  if (xyz[0] && xyz[1] && xyz[2])
    for (std::size_t row = 0; row < c.height; ++row)
      for (std::size_t col = 0; col < c.width; ++col) {
        const std::uint8_t* point = c.data.data () + row * c.row_step + col * c.point_step;
        soup.vertices.emplace_back (readField (point, *xyz[0]), readField (point, *xyz[1]),
                                    readField (point, *xyz[2]));
      }
  soup.triangles.reserve (mesh.polygons.size ());
  for (const auto& poly : mesh.polygons) {
    if (poly.vertices.size () != 3)
      continue;
    const Triangle t{static_cast<std::uint32_t> (poly.vertices[0]),  // negative -> huge: dropped
                     static_cast<std::uint32_t> (poly.vertices[1]),
                     static_cast<std::uint32_t> (poly.vertices[2])};
    if (*std::max_element (t.begin (), t.end ()) < soup.vertices.size ())
      soup.triangles.push_back (t);
  }
  return soup;
}

bool
loadTriangleMesh (const std::string& path, TriangleSoup& out)
{
  pcl::PolygonMesh mesh;
  if (pcl::io::loadPLYFile (path, mesh) < 0)
    return false;
  out = toTriangleSoup (mesh);
  return true;
}

double
meanSpacing (const std::vector<Eigen::Vector3f>& points)
{
  if (points.size () < 2)
    return 0.0;
  const BucketGrid g = spacingGrid (points);
  std::vector<Eigen::Vector3f> sorted (points.size ());  // in cell order: cells are contiguous
  for (std::size_t k = 0; k < sorted.size (); ++k)
    sorted[k] = points[g.items[k]];
  std::once_flag tree_once;
  std::unique_ptr<const CellTree> tree;  // for isolated points only
  std::vector<double> nn (points.size ());
  const long long n = static_cast<long long> (points.size ());
#pragma omp parallel for schedule(dynamic, 4096)
  for (long long k = 0; k < n; ++k) {
    const Eigen::Vector3d p = sorted[k].cast<double> ();
    const auto visit = [&] (std::int64_t slot, double& best) {
      for (std::uint32_t j = slot < 0 ? 0 : g.begin[slot]; slot >= 0 && j < g.end[slot]; ++j)
        if (j != k)
          best = std::min (best, (sorted[j].cast<double> () - p).squaredNorm ());
    };
    double best_squared = kInf;
    if (ringSearch (g, p, 3, best_squared, visit)) {
      nn[g.items[k]] = std::sqrt (best_squared);
      continue;
    }
    std::call_once (tree_once, [&] { tree = std::make_unique<const CellTree> (g); });
    nn[g.items[k]] = farSearch (g, *tree, p, best_squared, visit);
  }
  return sequentialMean (nn);
}

std::vector<Eigen::Vector3f>
sampleTriangles (const TriangleSoup& mesh, std::size_t n, std::uint32_t seed)
{
  std::vector<double> cdf (mesh.triangles.size ());
  double total = 0.0;
  for (std::size_t i = 0; i < cdf.size (); ++i)
    cdf[i] = total += triangleArea (mesh.vertices, mesh.triangles[i]);
  std::vector<Eigen::Vector3f> out;
  if (!(total > 0.0))
    return out;
  out.reserve (n);
  std::mt19937 rng (seed);
  const auto uniform = [&rng] { return (rng () + 0.5) * 0x1.0p-32; };  // (0, 1)
  std::vector<double> pick (n);  // sorted: one walk over the cdf, samples in triangle order
  for (auto& u : pick)
    u = uniform () * total;
  std::sort (pick.begin (), pick.end ());
  std::size_t t = 0;
  for (const double u : pick) {
    while (t + 1 < cdf.size () && !(u < cdf[t]))
      ++t;
    const double s = std::sqrt (uniform ()), r2 = uniform ();
    const Triangle& tri = mesh.triangles[t];
    const Eigen::Vector3d p = vertex (mesh.vertices, tri[0]) * (1.0 - s) +
                              vertex (mesh.vertices, tri[1]) * (s * (1.0 - r2)) +
                              vertex (mesh.vertices, tri[2]) * (s * r2);
    out.emplace_back (p.cast<float> ());
  }
  return out;
}

struct TriangleDistance::Grid {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Triangle> triangles;  ///< valid ones, in cell order
  BucketGrid cells;
  mutable std::once_flag tree_once;
  mutable std::unique_ptr<const CellTree> tree;  ///< built on the first far query

  explicit Grid (const TriangleSoup& mesh);

  void
  visitSlot (std::int64_t slot, const Eigen::Vector3d& p, double& best_squared) const
  {
    for (std::uint32_t i = slot < 0 ? 0 : cells.begin[slot]; slot >= 0 && i < cells.end[slot]; ++i)
      best_squared = std::min (best_squared, distanceSquared (p, vertices, triangles[cells.items[i]]));
  }

};

TriangleDistance::Grid::Grid (const TriangleSoup& mesh) : vertices (mesh.vertices)
{
  Eigen::AlignedBox3d box;
  for (const auto& t : mesh.triangles)
    if (*std::max_element (t.begin (), t.end ()) < vertices.size ()) {
      triangles.push_back (t);
      for (const std::uint32_t i : t)
        box.extend (vertex (vertices, i));
    }
  if (triangles.empty ())
    return;
  cells = BucketGrid (box, chooseCellSize (vertices, triangles, box.diagonal ().maxCoeff ()));
  // Sorted by the cell of the centroid, so that the registrations stay cache-local.
  std::vector<std::pair<std::uint64_t, Triangle>> keyed (triangles.size ());
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < triangles.size (); ++i) {
    const Triangle& t = triangles[i];
    const Eigen::Vector3d centroid =
        (vertex (vertices, t[0]) + vertex (vertices, t[1]) + vertex (vertices, t[2])) / 3.0;
    keyed[i] = {packKey (cells.cellOf (centroid)), t};
  }
  std::sort (keyed.begin (), keyed.end ());
  for (std::size_t i = 0; i < keyed.size (); ++i) {
    triangles[i] = keyed[i].second;
    distinct += (i == 0 || keyed[i].first != keyed[i - 1].first) ? 1 : 0;
  }
  keyed = {};
  cells.fill ([this] (auto visit) {
    for (std::uint32_t i = 0; i < triangles.size (); ++i) {
      const Triangle& t = triangles[i];
      forEachTriangleCell (cells, vertex (vertices, t[0]), vertex (vertices, t[1]),
                           vertex (vertices, t[2]), [&] (std::uint64_t key) { visit (key, i); });
    }
  }, distinct + distinct / 2);
}

TriangleDistance::TriangleDistance (const TriangleSoup& mesh) : grid_ (std::make_shared<const Grid> (mesh))
{}

double
TriangleDistance::distance (const Eigen::Vector3f& point) const
{
  const Grid& g = *grid_;
  if (g.triangles.empty ())
    return kInf;
  const Eigen::Vector3d p = point.cast<double> ();
  double best_squared = kInf;
  const auto visit = [&g, &p] (std::int64_t slot, double& best) { g.visitSlot (slot, p, best); };
  if (ringSearch (g.cells, p, 2, best_squared, visit))  // else far from the surface
    return std::sqrt (best_squared);
  std::call_once (g.tree_once, [&g] { g.tree = std::make_unique<const CellTree> (g.cells); });
  return farSearch (g.cells, *g.tree, p, best_squared, visit);
}

bool
TriangleDistance::within (const Eigen::Vector3f& point, double radius) const
{
  const Grid& g = *grid_;
  if (g.triangles.empty () || !(radius >= 0.0))
    return false;
  const Eigen::Vector3d p = point.cast<double> ();
  const Eigen::Array3d lo = ((p.array () - radius - g.cells.origin.array ()) / g.cells.cell).floor ();
  const Eigen::Array3d hi = ((p.array () + radius - g.cells.origin.array ()) / g.cells.cell).floor ();
  const Eigen::Array3d top = (g.cells.count - 1).cast<double> ();
  if ((hi < 0.0).any () || (lo > top).any ())
    return false;
  const Index3 from = lo.max (0.0).cast<std::int64_t> (), to = hi.min (top).cast<std::int64_t> ();
  if ((to - from + 1).prod () > 64)  // a radius of several cells: the ring search is cheaper
    return distance (point) <= radius;
  const double r2 = radius * radius;
  for (std::int64_t z = from.z (); z <= to.z (); ++z)
    for (std::int64_t y = from.y (); y <= to.y (); ++y)
      for (std::int64_t x = from.x (); x <= to.x (); ++x) {
        const std::int64_t slot = g.cells.slotOf (packKey (Index3 (x, y, z)));
        for (std::uint32_t i = slot < 0 ? 0 : g.cells.begin[slot]; slot >= 0 && i < g.cells.end[slot]; ++i)
          if (distanceSquared (p, g.vertices, g.triangles[g.cells.items[i]]) <= r2)
            return true;
      }
  return false;
}

MeshQuality
evaluateTopology (const TriangleSoup& mesh)
{
  MeshQuality q;
  q.vertices = mesh.vertices.size ();
  q.triangles = mesh.triangles.size ();
  if (mesh.triangles.empty ()) {
    q.boundary_edge_pct = 100.0;
    return q;
  }
  q.tri_per_point = static_cast<double> (q.triangles) / q.vertices;
  countTopology (mesh.triangles, q);
  measureAngles (mesh, q);
  return q;
}

MeshQuality
evaluateAgainstMesh (const TriangleSoup& recon, const TriangleSoup& ground_truth,
                     std::size_t samples, double h_override)
{
  MeshQuality q = evaluateTopology (recon);
  q.spacing_h = h_override > 0.0 ? h_override : meanSpacing (ground_truth.vertices);
  double gt_area = 0.0;
  for (const auto& t : ground_truth.triangles)
    gt_area += triangleArea (ground_truth.vertices, t);
  q.area_ratio = gt_area > 0.0 ? q.area / gt_area : 0.0;
  if (recon.triangles.empty ()) {
    setNothingReconstructed (q);
    return q;
  }
  const TriangleDistance truth (ground_truth), output (recon);
  std::vector<double> accuracy = distancesInH (truth, sampleTriangles (recon, samples, 1), q.spacing_h);
  std::vector<double> completeness =
      distancesInH (output, sampleTriangles (ground_truth, samples, 2), q.spacing_h);
  fillSampleFigures (accuracy, completeness, q);
  return q;
}

MeshQuality
evaluateAgainstShape (const TriangleSoup& recon, const Shape& shape, double h, std::size_t samples)
{
  MeshQuality q = evaluateTopology (recon);
  q.spacing_h = h;
  q.area_ratio = q.area / shape.area ();
  if (recon.triangles.empty ()) {
    setNothingReconstructed (q);
    return q;
  }
  const std::vector<Eigen::Vector3f> recon_samples = sampleTriangles (recon, samples, 1);
  std::vector<double> accuracy (recon_samples.size ());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < recon_samples.size (); ++i)
    accuracy[i] = std::abs (shape.signedDistance (recon_samples[i].cast<double> ())) / h;
  std::vector<Eigen::Vector3f> truth_samples;
  truth_samples.reserve (samples);
  for (const auto& p : shape.sampleSurface (samples, 2))
    truth_samples.emplace_back (p.cast<float> ());
  std::vector<double> completeness = distancesInH (TriangleDistance (recon), truth_samples, h);
  fillSampleFigures (accuracy, completeness, q);
  return q;
}

} // namespace fan_mesh_tools
