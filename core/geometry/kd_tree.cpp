#include "core/geometry/kd_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>

namespace haptoscope::geometry {

namespace {

// nanoflann dataset adaptor over a Cloud.
struct CloudAdaptor {
  const Cloud* cloud = nullptr;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return cloud->size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*cloud)[i][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box& /*box*/) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                                 CloudAdaptor, 3, std::size_t>;

// Result set collecting everything within a squared radius (version-independent replacement for
// nanoflann's RadiusResultSet, whose element type changed between releases).
class RadiusCollector {
 public:
  // nanoflann keeps a candidate only when its squared distance is < worstDist(): report the next
  // representable value so points exactly on the sphere are included.
  explicit RadiusCollector(double radius_sq)
      : radius_sq_(radius_sq), bound_(std::nextafter(radius_sq, std::numeric_limits<double>::infinity())) {}
  void init() {}
  void clear() { found_.clear(); }
  [[nodiscard]] std::size_t size() const { return found_.size(); }
  [[nodiscard]] bool full() const { return true; }
  bool addPoint(double dist_sq, std::size_t index) {
    if (dist_sq <= radius_sq_) found_.push_back({static_cast<int>(index), dist_sq});
    return true;
  }
  [[nodiscard]] double worstDist() const { return bound_; }
  std::vector<Neighbour>& found() { return found_; }

 private:
  double radius_sq_;
  double bound_;
  std::vector<Neighbour> found_;  // distance holds the squared distance until finish()
};

// Single nearest neighbour starting from a known candidate (its squared distance bounds the search).
class SeededNearest {
 public:
  SeededNearest(std::size_t index, double dist_sq) : index_(index), dist_sq_(dist_sq) {}
  void init() {}
  [[nodiscard]] std::size_t size() const { return 1; }
  [[nodiscard]] bool full() const { return true; }
  bool addPoint(double dist_sq, std::size_t index) {
    if (dist_sq < dist_sq_) {
      dist_sq_ = dist_sq;
      index_ = index;
    }
    return true;
  }
  [[nodiscard]] double worstDist() const { return dist_sq_; }
  [[nodiscard]] std::size_t index() const { return index_; }

 private:
  std::size_t index_;
  double dist_sq_;
};

void sort_and_take_roots(std::vector<Neighbour>& v) {
  std::sort(v.begin(), v.end(), [](const Neighbour& a, const Neighbour& b) {
    return a.distance < b.distance || (a.distance == b.distance && a.index < b.index);
  });
  for (Neighbour& n : v) n.distance = std::sqrt(n.distance);
}

template <class ResultSet>
void find(const Tree& tree, ResultSet& result, const Vec3& query) {
#if defined(NANOFLANN_VERSION) && NANOFLANN_VERSION >= 0x150
  tree.findNeighbors(result, query.data(), nanoflann::SearchParameters(0.0f, false));
#else
  tree.findNeighbors(result, query.data(), nanoflann::SearchParams(32, 0.0f, false));
#endif
}

}  // namespace

struct KdTree::Impl {
  Cloud points;
  CloudAdaptor adaptor;
  std::unique_ptr<Tree> tree;  // null when empty

  explicit Impl(Cloud p) : points(std::move(p)) {
    adaptor.cloud = &points;
    if (!points.empty()) {
      tree = std::make_unique<Tree>(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
      tree->buildIndex();
    }
  }
};

KdTree::KdTree() : KdTree(Cloud{}) {}
KdTree::KdTree(Cloud points) : impl_(std::make_unique<Impl>(std::move(points))) {}
KdTree::~KdTree() = default;
KdTree::KdTree(KdTree&&) noexcept = default;
KdTree& KdTree::operator=(KdTree&&) noexcept = default;

const Cloud& KdTree::points() const {
  static const Cloud kEmpty;
  return impl_ ? impl_->points : kEmpty;  // a moved-from tree behaves as empty
}

Neighbour KdTree::nearest(const Vec3& query) const {
  if (!impl_ || !impl_->tree) return {-1, std::numeric_limits<double>::infinity()};
  std::size_t index = 0;
  double dist_sq = 0.0;
  nanoflann::KNNResultSet<double, std::size_t, std::size_t> result(1);
  result.init(&index, &dist_sq);
  find(*impl_->tree, result, query);
  return {static_cast<int>(index), std::sqrt(dist_sq)};
}

Neighbour KdTree::nearest(const Vec3& query, int hint) const {
  if (!impl_ || !impl_->tree || hint < 0 || static_cast<std::size_t>(hint) >= impl_->points.size()) {
    return nearest(query);
  }
  const std::size_t h = static_cast<std::size_t>(hint);
  SeededNearest result(h, (impl_->points[h] - query).squaredNorm());
  find(*impl_->tree, result, query);
  return {static_cast<int>(result.index()), std::sqrt(result.worstDist())};
}

Neighbour KdTree::nearest_within(const Vec3& query, double max_distance, int hint) const {
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  const Neighbour none{-1, std::numeric_limits<double>::infinity()};
  if (!impl_ || !impl_->tree || !(max_distance >= 0.0)) return none;
  // nanoflann adds a point only when strictly nearer than the bound: widen max^2 by a relative 1e-9 so
  // a point at exactly max_distance is found; the distance test below still decides.
  double bound_sq = max_distance * max_distance * (1.0 + 1e-9);
  std::size_t seed = kNone;
  if (hint >= 0 && static_cast<std::size_t>(hint) < impl_->points.size()) {
    const double d = (impl_->points[static_cast<std::size_t>(hint)] - query).squaredNorm();
    if (d < bound_sq) {
      seed = static_cast<std::size_t>(hint);
      bound_sq = d;
    }
  }
  SeededNearest result(seed, bound_sq);
  find(*impl_->tree, result, query);
  if (result.index() == kNone) return none;
  const double distance = std::sqrt(result.worstDist());
  return distance <= max_distance ? Neighbour{static_cast<int>(result.index()), distance} : none;
}

std::vector<Neighbour> KdTree::k_nearest(const Vec3& query, int k) const {
  if (!impl_ || !impl_->tree || k <= 0) return {};
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(k), impl_->points.size());
  std::vector<std::size_t> indices(n);
  std::vector<double> dist_sq(n);
  nanoflann::KNNResultSet<double, std::size_t, std::size_t> result(n);
  result.init(indices.data(), dist_sq.data());
  find(*impl_->tree, result, query);
  std::vector<Neighbour> out(result.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {static_cast<int>(indices[i]), dist_sq[i]};
  sort_and_take_roots(out);
  return out;
}

std::vector<Neighbour> KdTree::within_radius(const Vec3& query, double radius) const {
  if (!impl_ || !impl_->tree || !(radius >= 0.0)) return {};
  RadiusCollector result(radius * radius);
  find(*impl_->tree, result, query);
  std::vector<Neighbour> out = std::move(result.found());
  sort_and_take_roots(out);
  return out;
}

}  // namespace haptoscope::geometry
