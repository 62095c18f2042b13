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
  void grow(const Box& b) {
    grow(b.lo);
    grow(b.hi);
  }
  [[nodiscard]] double half_area() const {
    if (lo.x > hi.x) return 0.0;
    const Vec e = sub(hi, lo);
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
};

inline double axis(const Vec& v, int a) { return a == 0 ? v.x : (a == 1 ? v.y : v.z); }

// Flattened depth-first node: left child is the next node, `offset` is the right child (inner) or the
// first triangle (leaf, count > 0).
struct alignas(64) Node {
  double lo[3];
  double hi[3];
  std::int32_t offset;
  std::int32_t count;
};

// Slab test; returns the entry distance or +inf when missed.
inline double hit_box(const Node& n, const Vec& o, const Vec& inv, double t_min, double t_max) {
  double t0x = (n.lo[0] - o.x) * inv.x, t1x = (n.hi[0] - o.x) * inv.x;
  double t0y = (n.lo[1] - o.y) * inv.y, t1y = (n.hi[1] - o.y) * inv.y;
  double t0z = (n.lo[2] - o.z) * inv.z, t1z = (n.hi[2] - o.z) * inv.z;
  const double enter =
      std::max(std::max(std::min(t0x, t1x), std::min(t0y, t1y)), std::max(std::min(t0z, t1z), t_min));
  const double exit =
      std::min(std::min(std::max(t0x, t1x), std::max(t0y, t1y)), std::min(std::max(t0z, t1z), t_max));
  // Slab distances are rounded; widen by a few ulps so that a hit on a box face is never lost.
  return enter <= exit + 1e-12 * std::abs(exit) ? enter : INFINITY;
}

constexpr int kBins = 12;
constexpr int kMaxLeaf = 8;
constexpr double kTraversalCost = 1.0;  // relative to one triangle test

class Builder {
 public:
  Builder(const Mesh& mesh, std::vector<Node>& nodes, std::vector<int>& order)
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
    Node& n = nodes_[static_cast<std::size_t>(index)];
    // Padded boxes: a ray lying exactly in a box's face plane (zero direction component) or grazing
    // it within rounding still enters the box, so no triangle on the face is lost.
    n.lo[0] = b.lo.x - pad_, n.lo[1] = b.lo.y - pad_, n.lo[2] = b.lo.z - pad_;
    n.hi[0] = b.hi.x + pad_, n.hi[1] = b.hi.y + pad_, n.hi[2] = b.hi.z + pad_;
  }

  std::vector<Node>& nodes_;
  std::vector<int>& order_;
  std::vector<Box> boxes_;
  std::vector<Vec> centroids_;
  int max_depth_ = 0;
  double pad_ = 0.0;
};

inline Vec inverse(const Vec& d) {
  // A zero component becomes a huge finite value: (b - o) * inv stays a number (0 * inf would be NaN).
  auto inv = [](double c) { return 1.0 / (c != 0.0 ? c : 1e-300); };
  return {inv(d.x), inv(d.y), inv(d.z)};
}

}  // namespace

struct RayCaster::Impl {
  Mesh mesh;
  std::vector<Node> nodes;
  std::vector<Tri> tris;  // in BVH order
  std::vector<int> ids;   // original triangle index of tris[i]
  int max_depth = 0;      // tree depth: the traversal stack never holds more entries

  // Closest (any_hit = false) or first found (any_hit = true) hit; returns the index into tris or -1.
  template <bool any_hit>
  int traverse(const Vec& o, const Vec& d, double t_min, double& t_max) const {
    if (nodes.empty()) return -1;
    const Vec inv = inverse(d);
    std::array<int, 64> local;
    std::vector<int> heap;
    int* stack = local.data();
    if (max_depth > static_cast<int>(local.size())) {
      heap.resize(static_cast<std::size_t>(max_depth));
      stack = heap.data();
    }
    int top = 0;
    int found = -1;
    int node = 0;
    if (hit_box(nodes[0], o, inv, t_min, t_max) == INFINITY) return -1;
    for (;;) {
      const Node& n = nodes[static_cast<std::size_t>(node)];
      if (n.count > 0) {
        for (int i = n.offset, e = n.offset + n.count; i < e; ++i) {
          double t;
          if (intersect(tris[static_cast<std::size_t>(i)], o, d, t_min, t_max, t)) {
            t_max = t;
            found = i;
            if constexpr (any_hit) return found;
          }
        }
      } else {
        const int left = node + 1, right = n.offset;
        const double tl = hit_box(nodes[static_cast<std::size_t>(left)], o, inv, t_min, t_max);
        const double tr = hit_box(nodes[static_cast<std::size_t>(right)], o, inv, t_min, t_max);
        if (tl != INFINITY && tr != INFINITY) {
          const bool left_first = tl <= tr;
          node = left_first ? left : right;
          stack[top++] = left_first ? right : left;
          continue;
        }
        if (tl != INFINITY) {
          node = left;
          continue;
        }
        if (tr != INFINITY) {
          node = right;
          continue;
        }
      }
      // Pop the next node that may still hold a closer hit.
      for (;;) {
        if (top == 0) return found;
        node = stack[--top];
        if (hit_box(nodes[static_cast<std::size_t>(node)], o, inv, t_min, t_max) != INFINITY) break;
      }
    }
  }
};

RayCaster::RayCaster(const Mesh& mesh) : impl_(std::make_unique<Impl>()) {
  impl_->mesh = mesh;
  const Builder builder(impl_->mesh, impl_->nodes, impl_->ids);
  impl_->max_depth = builder.max_depth();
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
