// Ray casting through our own bounding-volume hierarchy.
//
// Why our own BVH rather than Embree or a VTK locator:
// - Embree (Debian's libembree3) is fast but single precision only; the simulator casts rays against
//   pads at sub-millimetre depths and the tests compare against a double-precision brute force with
//   1e-9 relative tolerance. It would also add a heavy runtime dependency to core. It stays in the
//   benchmark as the reference (bench/ray_caster.cpp) to keep us honest about speed.
// - vtkOBBTree / vtkCellLocator would drag VTK into core (VTK stays in widgets, DESIGN.md) and are
//   several times slower per ray than a flattened BVH.
// - A binned-SAH binary BVH with flattened depth-first nodes, iterative ordered traversal and
//   double-precision Moller-Trumbore is ~300 lines, deterministic and meets the 2M rays/s budget
//   on one core for ~100k triangles (bench figures in the bench output).

#include "core/sim/ray_caster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace haptoscope::sim {

namespace {

struct Vec {
  double x, y, z;
};

inline Vec sub(const Vec& a, const Vec& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline Vec cross(const Vec& a, const Vec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double dot(const Vec& a, const Vec& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec to_vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// Triangle as vertex 0 and its two edges (precomputed the same way the brute force computes them, so
// both give bit-identical t).
struct Tri {
  Vec v0, e1, e2;
};

inline Tri make_tri(const Mesh& mesh, int index) {
  const Eigen::Vector3i& f = mesh.triangles[static_cast<std::size_t>(index)];
  const Vec a = to_vec(mesh.vertices[static_cast<std::size_t>(f[0])]);
  const Vec b = to_vec(mesh.vertices[static_cast<std::size_t>(f[1])]);
  const Vec c = to_vec(mesh.vertices[static_cast<std::size_t>(f[2])]);
  return {a, sub(b, a), sub(c, a)};
}

// Moller-Trumbore, both faces; true with t when the ray hits inside (t_min, t_max].
inline bool intersect(const Tri& tri, const Vec& o, const Vec& d, double t_min, double t_max, double& t) {
  const Vec p = cross(d, tri.e2);
  const double det = dot(tri.e1, p);
  if (det == 0.0) return false;
  const double inv = 1.0 / det;
  const Vec s = sub(o, tri.v0);
  const double u = dot(s, p) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const Vec q = cross(s, tri.e1);
  const double v = dot(d, q) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  const double tt = dot(tri.e2, q) * inv;
  if (!(tt > t_min && tt <= t_max)) return false;
  t = tt;
  return true;
}

RayHit make_hit(const Tri& tri, int triangle, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                double t) {
  RayHit hit;
  hit.t = t;
  hit.triangle = triangle;
  hit.point = origin + t * direction;
  const Vec n = cross(tri.e1, tri.e2);
  hit.normal = Eigen::Vector3d(n.x, n.y, n.z).normalized();
  return hit;
}

struct Box {
  Vec lo{INFINITY, INFINITY, INFINITY};
  Vec hi{-INFINITY, -INFINITY, -INFINITY};
  void grow(const Vec& p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  void grow(const Box& b) {  // an empty b (lo = +inf, hi = -inf) leaves the box unchanged
    lo = {std::min(lo.x, b.lo.x), std::min(lo.y, b.lo.y), std::min(lo.z, b.lo.z)};
    hi = {std::max(hi.x, b.hi.x), std::max(hi.y, b.hi.y), std::max(hi.z, b.hi.z)};
  }
  [[nodiscard]] double half_area() const {
    if (lo.x > hi.x) return 0.0;
    const Vec e = sub(hi, lo);
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
};

inline double axis(const Vec& v, int a) { return a == 0 ? v.x : (a == 1 ? v.y : v.z); }

// Binary build node, depth first: the left child is the next node, `offset` is the right child (inner)
// or the first triangle (leaf, count > 0). Converted to Node2 for traversal.
struct BuildNode {
  double lo[3];
  double hi[3];
  std::int32_t offset;
  std::int32_t count;
};

// Traversal node: the boxes of both children in one cache line (float, rounded outwards), tested
// together in double precision with SSE2. child[k] is an inner node index (count[k] == 0) or the first
// triangle of a leaf (count[k] > 0).
struct alignas(64) Node2 {
  float lo_x[2], lo_y[2], lo_z[2];
  float hi_x[2], hi_y[2], hi_z[2];
  std::int32_t child[2];
  std::int32_t count[2];
};
static_assert(sizeof(Node2) == 64);

inline float round_down(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) > v) f = std::nextafter(f, -INFINITY);
  return f;
}
inline float round_up(double v) {
  float f = static_cast<float>(v);
  if (static_cast<double>(f) < v) f = std::nextafter(f, INFINITY);
  return f;
}

struct Ray {
  Vec o, d, inv;
};

// Slab test of both children; entry distances in t[0], t[1] (+inf when missed).
inline void hit_children(const Node2& n, const Ray& r, double t_min, double t_max, double t[2]) {
#if defined(__SSE2__)
  auto load = [](const float* f) {
    return _mm_cvtps_pd(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(f))));
  };
  const __m128d ox = _mm_set1_pd(r.o.x), oy = _mm_set1_pd(r.o.y), oz = _mm_set1_pd(r.o.z);
  const __m128d ix = _mm_set1_pd(r.inv.x), iy = _mm_set1_pd(r.inv.y), iz = _mm_set1_pd(r.inv.z);
  const __m128d t0x = _mm_mul_pd(_mm_sub_pd(load(n.lo_x), ox), ix),
                t1x = _mm_mul_pd(_mm_sub_pd(load(n.hi_x), ox), ix);
  const __m128d t0y = _mm_mul_pd(_mm_sub_pd(load(n.lo_y), oy), iy),
                t1y = _mm_mul_pd(_mm_sub_pd(load(n.hi_y), oy), iy);
  const __m128d t0z = _mm_mul_pd(_mm_sub_pd(load(n.lo_z), oz), iz),
                t1z = _mm_mul_pd(_mm_sub_pd(load(n.hi_z), oz), iz);
  const __m128d enter = _mm_max_pd(_mm_max_pd(_mm_min_pd(t0x, t1x), _mm_min_pd(t0y, t1y)),
                                   _mm_max_pd(_mm_min_pd(t0z, t1z), _mm_set1_pd(t_min)));
  __m128d exit = _mm_min_pd(_mm_min_pd(_mm_max_pd(t0x, t1x), _mm_max_pd(t0y, t1y)),
                            _mm_min_pd(_mm_max_pd(t0z, t1z), _mm_set1_pd(t_max)));
  // Slab distances are rounded; widen a little so that a hit on a box face is never lost.
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7FFFFFFFFFFFFFFFll));
  exit = _mm_add_pd(exit, _mm_mul_pd(_mm_and_pd(exit, abs_mask), _mm_set1_pd(1e-12)));
  const __m128d result = _mm_or_pd(_mm_and_pd(_mm_cmple_pd(enter, exit), enter),
                                   _mm_andnot_pd(_mm_cmple_pd(enter, exit), _mm_set1_pd(INFINITY)));
  _mm_storeu_pd(t, result);
#else
  const float* lo[3] = {n.lo_x, n.lo_y, n.lo_z};
  const float* hi[3] = {n.hi_x, n.hi_y, n.hi_z};
  const double o[3] = {r.o.x, r.o.y, r.o.z}, inv[3] = {r.inv.x, r.inv.y, r.inv.z};
  for (int k = 0; k < 2; ++k) {
    double enter = t_min, exit = t_max;
    for (int a = 0; a < 3; ++a) {
      const double t0 = (lo[a][k] - o[a]) * inv[a], t1 = (hi[a][k] - o[a]) * inv[a];
      enter = std::max(enter, std::min(t0, t1));
      exit = std::min(exit, std::max(t0, t1));
    }
    t[k] = enter <= exit + 1e-12 * std::abs(exit) ? enter : INFINITY;
  }
#endif
}

constexpr int kBins = 12;
constexpr int kMaxLeaf = 8;
constexpr double kTraversalCost = 2.0;  // relative to one triangle test

class Builder {
 public:
  Builder(const Mesh& mesh, std::vector<BuildNode>& nodes, std::vector<int>& order)
      : nodes_(nodes), order_(order) {
    const std::size_t n = mesh.triangles.size();
    boxes_.resize(n);
    centroids_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Tri t = make_tri(mesh, static_cast<int>(i));
      Box b;
      b.grow(t.v0);
      b.grow(Vec{t.v0.x + t.e1.x, t.v0.y + t.e1.y, t.v0.z + t.e1.z});
      b.grow(Vec{t.v0.x + t.e2.x, t.v0.y + t.e2.y, t.v0.z + t.e2.z});
      boxes_[i] = b;
      centroids_[i] = {(b.lo.x + b.hi.x) * 0.5, (b.lo.y + b.hi.y) * 0.5, (b.lo.z + b.hi.z) * 0.5};
    }
    Box scene;
    for (const Box& b : boxes_) scene.grow(b);
    if (n > 0) {
      const Vec e = sub(scene.hi, scene.lo);
      pad_ = 1e-9 * std::max({e.x, e.y, e.z, 1e-3});
    }
    order_.resize(n);
    std::iota(order_.begin(), order_.end(), 0);
    nodes_.clear();
    nodes_.reserve(2 * n + 1);
    if (n > 0) build(0, static_cast<int>(n), 1);
  }

  [[nodiscard]] int max_depth() const { return max_depth_; }

 private:
  int build(int begin, int end, int depth) {
    max_depth_ = std::max(max_depth_, depth);
    const int index = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    Box bounds, cbounds;
    for (int i = begin; i < end; ++i) {
      bounds.grow(boxes_[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])]);
      cbounds.grow(centroids_[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])]);
    }
    set_bounds(index, bounds);
    const int count = end - begin;
    int best_axis = -1, best_bin = -1;
    double best_cost = INFINITY;
    if (count > 2) find_split(begin, end, cbounds, best_axis, best_bin, best_cost);
    const double leaf_cost = static_cast<double>(count);
    const bool split =
        best_axis >= 0 &&
        (best_cost / std::max(bounds.half_area(), 1e-300) + kTraversalCost < leaf_cost || count > kMaxLeaf);
    if (!split) {
      nodes_[static_cast<std::size_t>(index)].offset = begin;
      nodes_[static_cast<std::size_t>(index)].count = count;
      return index;
    }
    const double lo = axis(cbounds.lo, best_axis);
    const double scale = kBins / (axis(cbounds.hi, best_axis) - lo);
    const auto mid_it = std::partition(order_.begin() + begin, order_.begin() + end, [&](int tri) {
      return bin_of(axis(centroids_[static_cast<std::size_t>(tri)], best_axis), lo, scale) <= best_bin;
    });
    int mid = static_cast<int>(mid_it - order_.begin());
    if (mid == begin || mid == end) mid = begin + count / 2;  // cannot happen with a valid bin; be safe
    build(begin, mid, depth + 1);
    const int right = build(mid, end, depth + 1);
    nodes_[static_cast<std::size_t>(index)].offset = right;
    nodes_[static_cast<std::size_t>(index)].count = 0;
    return index;
  }

  static int bin_of(double c, double lo, double scale) {
    return std::clamp(static_cast<int>((c - lo) * scale), 0, kBins - 1);
  }

  // Binned SAH over all three axes; best_cost is the unnormalised sum A_L N_L + A_R N_R.
  void find_split(int begin, int end, const Box& cbounds, int& best_axis, int& best_bin,
                  double& best_cost) const {
    for (int a = 0; a < 3; ++a) {
      const double lo = axis(cbounds.lo, a), hi = axis(cbounds.hi, a);
      if (!(hi > lo)) continue;
      const double scale = kBins / (hi - lo);
      std::array<Box, kBins> bin_box;
      std::array<int, kBins> bin_count{};
      for (int i = begin; i < end; ++i) {
        const auto tri = static_cast<std::size_t>(order_[static_cast<std::size_t>(i)]);
        const int b = bin_of(axis(centroids_[tri], a), lo, scale);
        bin_box[static_cast<std::size_t>(b)].grow(boxes_[tri]);
        ++bin_count[static_cast<std::size_t>(b)];
      }
      std::array<double, kBins> right_cost{};
      Box acc;
      int n = 0;
      for (int b = kBins - 1; b > 0; --b) {
        acc.grow(bin_box[static_cast<std::size_t>(b)]);
        n += bin_count[static_cast<std::size_t>(b)];
        right_cost[static_cast<std::size_t>(b)] = n == 0 ? 0.0 : acc.half_area() * n;
      }
      acc = Box{};
      n = 0;
      for (int b = 0; b < kBins - 1; ++b) {
        acc.grow(bin_box[static_cast<std::size_t>(b)]);
        n += bin_count[static_cast<std::size_t>(b)];
        const int n_right = (end - begin) - n;
        if (n == 0 || n_right == 0) continue;
        const double cost = acc.half_area() * n + right_cost[static_cast<std::size_t>(b + 1)];
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = a;
          best_bin = b;
        }
      }
    }
  }

  void set_bounds(int index, const Box& b) {
    BuildNode& n = nodes_[static_cast<std::size_t>(index)];
    // Padded boxes: a ray lying exactly in a box's face plane (zero direction component) or grazing
    // it within rounding still enters the box, so no triangle on the face is lost.
    n.lo[0] = b.lo.x - pad_, n.lo[1] = b.lo.y - pad_, n.lo[2] = b.lo.z - pad_;
    n.hi[0] = b.hi.x + pad_, n.hi[1] = b.hi.y + pad_, n.hi[2] = b.hi.z + pad_;
  }

  std::vector<BuildNode>& nodes_;
  std::vector<int>& order_;
  std::vector<Box> boxes_;
  std::vector<Vec> centroids_;
  int max_depth_ = 0;
  double pad_ = 0.0;
};

inline Vec inverse(const Vec& d) {
  // A zero component becomes a huge finite value: (b - o) * inv stays a number (0 * inf would be NaN);
  // the padded boxes make a ray lying in a box plane count as inside.
  auto inv = [](double c) { return 1.0 / (c != 0.0 ? c : 1e-300); };
  return {inv(d.x), inv(d.y), inv(d.z)};
}

// Converts the binary build tree into Node2 (each inner build node becomes one Node2 holding its
// children's boxes); returns the index of the emitted node.
int emit(const std::vector<BuildNode>& build, int index, std::vector<Node2>& out) {
  const int self = static_cast<int>(out.size());
  out.emplace_back();
  const BuildNode& b = build[static_cast<std::size_t>(index)];
  const int children[2] = {index + 1, b.offset};
  for (int k = 0; k < 2; ++k) {
    const BuildNode& c = build[static_cast<std::size_t>(children[k])];
    Node2& n = out[static_cast<std::size_t>(self)];
    n.lo_x[k] = round_down(c.lo[0]), n.lo_y[k] = round_down(c.lo[1]), n.lo_z[k] = round_down(c.lo[2]);
    n.hi_x[k] = round_up(c.hi[0]), n.hi_y[k] = round_up(c.hi[1]), n.hi_z[k] = round_up(c.hi[2]);
    n.count[k] = c.count;
    n.child[k] = c.count > 0 ? c.offset : 0;
    if (c.count == 0) {
      const int child = emit(build, children[k], out);
      out[static_cast<std::size_t>(self)].child[k] = child;
    }
  }
  return self;
}

}  // namespace

struct RayCaster::Impl {
  Mesh mesh;
  std::vector<Node2> nodes;  // empty when the whole tree is one leaf
  std::vector<Tri> tris;     // in BVH order
  std::vector<int> ids;      // original triangle index of tris[i]
  int max_depth = 0;         // tree depth: the traversal stack never holds more entries

  // Tests the triangles [first, first + count); true when any_hit and a hit was found.
  template <bool any_hit>
  bool leaf(int first, int count, const Ray& r, double t_min, double& t_max, int& found) const {
    for (int i = first, e = first + count; i < e; ++i) {
      double t;
      if (intersect(tris[static_cast<std::size_t>(i)], r.o, r.d, t_min, t_max, t)) {
        t_max = t;
        found = i;
        if constexpr (any_hit) return true;
      }
    }
    return false;
  }

  // Closest (any_hit = false) or first found (any_hit = true) hit; returns the index into tris or -1.
  template <bool any_hit>
  int traverse(const Vec& o, const Vec& d, double t_min, double& t_max) const {
    int found = -1;
    if (tris.empty()) return found;
    const Ray r{o, d, inverse(d)};
    if (nodes.empty()) {  // a single leaf: no boxes worth testing
      leaf<any_hit>(0, static_cast<int>(tris.size()), r, t_min, t_max, found);
      return found;
    }
    struct Entry {
      int node;
      double t;
    };
    std::array<Entry, 64> local;
    std::vector<Entry> heap;
    Entry* stack = local.data();
    if (max_depth > static_cast<int>(local.size())) {
      heap.resize(static_cast<std::size_t>(max_depth));
      stack = heap.data();
    }
    int top = 0;
    int node = 0;
    for (;;) {
      const Node2& n = nodes[static_cast<std::size_t>(node)];
      double t[2];
      hit_children(n, r, t_min, t_max, t);
      const int near = t[1] < t[0] ? 1 : 0, far = 1 - near;
      // Start fetching what we are about to read: random rays make most node/triangle reads misses.
      for (int k = 0; k < 2; ++k) {
        if (t[k] == INFINITY) continue;
        if (n.count[k] > 0) {
          __builtin_prefetch(&tris[static_cast<std::size_t>(n.child[k])]);
        } else {
          __builtin_prefetch(&nodes[static_cast<std::size_t>(n.child[k])]);
        }
      }
      // Leaves first (nearest first): their hits shrink t_max before inner children are entered.
      for (const int k : {near, far}) {
        if (n.count[k] > 0 && t[k] != INFINITY) {
          if (leaf<any_hit>(n.child[k], n.count[k], r, t_min, t_max, found)) return found;
        }
      }
      // A leaf hit may have lowered t_max below the entry of the other child (same widening as the box test).
      const double limit = t_max + 1e-12 * std::abs(t_max);
      const bool in_near = n.count[near] == 0 && t[near] != INFINITY && t[near] <= limit;
      const bool in_far = n.count[far] == 0 && t[far] != INFINITY && t[far] <= limit;
      if (in_near) {
        if (in_far) stack[top++] = {n.child[far], t[far]};
        node = n.child[near];
        continue;
      }
      if (in_far) {
        node = n.child[far];
        continue;
      }
      // Pop the next node that may still hold a closer hit.
      for (;;) {
        if (top == 0) return found;
        const Entry& e = stack[--top];
        if (e.t <= t_max + 1e-12 * std::abs(t_max)) {
          node = e.node;
          break;
        }
      }
    }
  }
};

RayCaster::RayCaster(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->mesh = mesh;
  std::vector<BuildNode> build;
  const Builder builder(impl_->mesh, build, impl_->ids);
  impl_->max_depth = builder.max_depth();
  if (!build.empty() && build.front().count == 0) {
    impl_->nodes.reserve(build.size() / 2 + 1);
    emit(build, 0, impl_->nodes);
  }
  impl_->tris.reserve(impl_->ids.size());
  for (int id : impl_->ids) impl_->tris.push_back(make_tri(impl_->mesh, id));
}

RayCaster::~RayCaster() = default;
RayCaster::RayCaster(RayCaster&&) noexcept = default;
RayCaster& RayCaster::operator=(RayCaster&&) noexcept = default;

std::optional<RayHit> RayCaster::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                      double t_max, double t_min) const {
  double t = t_max;
  const int i = impl_->traverse<false>(to_vec(origin), to_vec(direction), t_min, t);
  if (i < 0) return std::nullopt;
  return make_hit(impl_->tris[static_cast<std::size_t>(i)], impl_->ids[static_cast<std::size_t>(i)], origin,
                  direction, t);
}

bool RayCaster::occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                         double t_min) const {
  double t = t_max;
  return impl_->traverse<true>(to_vec(origin), to_vec(direction), t_min, t) >= 0;
}

const Mesh& RayCaster::mesh() const { return impl_->mesh; }

std::optional<RayHit> cast_brute_force(const Mesh& mesh, const Eigen::Vector3d& origin,
                                       const Eigen::Vector3d& direction, double t_max, double t_min) {
  const Vec o = to_vec(origin), d = to_vec(direction);
  int best = -1;
  double best_t = t_max;
  for (int i = 0; i < static_cast<int>(mesh.triangles.size()); ++i) {
    double t;
    if (intersect(make_tri(mesh, i), o, d, t_min, best_t, t)) {
      best_t = t;
      best = i;
    }
  }
  if (best < 0) return std::nullopt;
  return make_hit(make_tri(mesh, best), best, origin, direction, best_t);
}

}  // namespace haptoscope::sim
