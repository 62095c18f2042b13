#include "core/recognition/geometric_triples.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <numbers>

namespace haptoscope::recognition {
namespace {

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

// [(d - tol)^2, (d + tol)^2] widened by a relative 1e-9, so every candidate the exact test
// (distance_matches) accepts passes it; the exact test still decides.
void band(double d, double tol, double& lo_sq, double& hi_sq) {
  const double lo = std::max(0.0, d - tol), hi = d + tol;
  lo_sq = lo * lo * (1.0 - 1e-9);
  hi_sq = hi * hi * (1.0 + 1e-9);
}

bool in_band(double sq, double lo, double hi) { return sq >= lo && sq <= hi; }

// |acos(c) - t| <= tol holds only for c in [cos(min(pi, t + tol)), cos(max(0, t - tol))] (acos falls
// monotonically); the range is widened by 1e-9, far beyond the rounding of either side, so the
// exact test still decides.
template <typename Bands>
Bands cos_bands(const std::array<double, 3>& t, double tol) {
  Bands b;
  for (int k = 0; k < 3; ++k) {
    // At the ends of [0, pi] no bound (the exact test clamps the cosine into [-1, 1]).
    constexpr double kInf = std::numeric_limits<double>::infinity();
    b.lo[k] = t[k] + tol >= std::numbers::pi ? -kInf : std::cos(t[k] + tol) - 1e-9;
    b.hi[k] = t[k] - tol <= 0.0 ? kInf : std::cos(t[k] - tol) + 1e-9;
  }
  return b;
}

}  // namespace

std::array<double, 3> pair_angles(const geometry::Vec3& p_a, const Eigen::Vector3d& n_a,
                                  const geometry::Vec3& p_b, const Eigen::Vector3d& n_b) {
  const Eigen::Vector3d d = p_b - p_a;
  const double len = d.norm();
  const Eigen::Vector3d u = len > 0.0 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitX();
  return {angle(n_a, n_b), angle(n_a, u), angle(n_b, u)};
}

bool pair_angles_match(const std::array<double, 3>& a, const std::array<double, 3>& b, double tol) {
  return std::abs(a[0] - b[0]) <= tol && std::abs(a[1] - b[1]) <= tol && std::abs(a[2] - b[2]) <= tol;
}

std::vector<CoarseRef> geometric_first_candidates(const database::Database& db) {
  std::vector<CoarseRef> firsts;
  for (std::size_t o = 0; o < db.objects.size(); ++o) {
    const auto& m = db.objects[o].model;
    if (m.coarse_normals.size() != m.coarse_points.size()) continue;
    for (std::size_t j = 0; j < m.coarse_points.size(); ++j)
      if (m.coarse_normals[j].squaredNorm() > 0.5)
        firsts.push_back({static_cast<int>(o), static_cast<int>(j)});
  }
  return firsts;
}

double fast_acos(double x) {
  x = std::clamp(x, -1.0, 1.0);
  const double ax = std::abs(x);
  const double r = std::sqrt(1.0 - ax) * (1.5707288 + ax * (-0.2121144 + ax * (0.0742610 - 0.0187293 * ax)));
  return x >= 0.0 ? r : std::numbers::pi - r;
}

bool group_may_match(const PointGroup& g, const geometry::Vec3& q, const Eigen::Vector3d& m, double lo,
                     double hi, const std::array<double, 3>& target, double tol) {
  constexpr double kMargin = 1e-3;  // rad: beyond fast_acos's error (3 x 5e-5) and any rounding
  if (!(std::abs(m.squaredNorm() - 1.0) <= 2e-6)) return true;  // not a unit normal: no angle bound
  const Eigen::Vector3d w = g.center - q;
  const double D = w.norm();
  const double slack = 1e-9 * (D + g.radius);                                // m: rounding of the distances
  if (D + g.radius < lo - slack || D - g.radius > hi + slack) return false;  // outside the band
  const double t = tol + kMargin;
  // angle(m, n) within g.spread of angle(m, axis) (triangle inequality of angles).
  if (std::abs(fast_acos(m.dot(g.axis)) - target[0]) > t + g.spread) return false;
  if (D <= g.radius * (1.0 + 1e-9) + slack) return true;  // q inside the sphere: any direction
  // The direction u from q to any point of the sphere lies within psi = asin(r / D) of w / D.
  const double psi = std::numbers::pi / 2 - fast_acos(g.radius / D);
  const Eigen::Vector3d wd = w / D;
  if (std::abs(fast_acos(m.dot(wd)) - target[1]) > t + psi) return false;        // angle(m, u)
  return std::abs(fast_acos(g.axis.dot(wd)) - target[2]) <= t + psi + g.spread;  // angle(n, u)
}

namespace {

// The dominant axis and sign of a normal: 0..5 (+x, -x, +y, -y, +z, -z).
int normal_bucket(const Eigen::Vector3d& n) {
  int axis = 0;
  n.cwiseAbs().maxCoeff(&axis);
  return 2 * axis + (n[axis] < 0.0 ? 1 : 0);
}

PointGroup make_group(const geometry::Cloud& pts, const std::vector<Eigen::Vector3d>& nrm,
                      const std::vector<int>& order, int begin, int end) {
  PointGroup g;
  g.begin = begin;
  g.end = end;
  Eigen::Vector3d lo = pts[static_cast<std::size_t>(order[static_cast<std::size_t>(begin)])], hi = lo;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  bool unit = true;
  for (int k = begin; k < end; ++k) {
    const std::size_t j = static_cast<std::size_t>(order[static_cast<std::size_t>(k)]);
    lo = lo.cwiseMin(pts[j]);
    hi = hi.cwiseMax(pts[j]);
    sum += nrm[j];
    unit = unit && std::abs(nrm[j].norm() - 1.0) <= 1e-6;
  }
  g.center = 0.5 * (lo + hi);
  for (int k = begin; k < end; ++k)
    g.radius = std::max(
        g.radius, (pts[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])] - g.center).norm());
  g.radius = g.radius * (1.0 + 1e-9) + 1e-12;
  if (!unit || !(sum.norm() > 1e-6)) {  // no cone bound: any normal
    g.spread = std::numbers::pi;
    return g;
  }
  g.axis = sum.normalized();
  for (int k = begin; k < end; ++k)
    g.spread = std::max(
        g.spread,
        std::acos(std::clamp(g.axis.dot(nrm[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])]),
                             -1.0, 1.0)));
  g.spread += 1e-6;
  return g;
}

}  // namespace

GeometricIndex::GeometricIndex(const database::Database& db, std::vector<CoarseRef> firsts)
    : firsts_(std::move(firsts)), objects_(db.objects.size()) {
  std::size_t total = 0;
  for (const auto& o : db.objects) {
    signature_offset_.push_back(total);
    total += o.model.coarse_points.size();
  }
  signatures_.assign(total * kDistanceBins, 0);
  signature_state_ = std::make_unique<std::atomic<std::uint8_t>[]>(total);
  for (std::size_t i = 0; i < total; ++i) signature_state_[i].store(0, std::memory_order_relaxed);
  constexpr double kCell = 0.02;  // m: cell edge (a project choice; the shells are 2 triplet_dist_tol wide)
  for (std::size_t o = 0; o < db.objects.size(); ++o) {
    const auto& m = db.objects[o].model;
    if (m.coarse_normals.size() != m.coarse_points.size()) continue;
    objects_[o].coarse_points = m.coarse_points;
    objects_[o].coarse_normals = m.coarse_normals;
    std::vector<std::pair<std::array<long, 4>, int>> keyed;  // (cell x, y, z, normal bucket), point
    for (std::size_t j = 0; j < m.coarse_points.size(); ++j) {
      if (!(m.coarse_normals[j].squaredNorm() > 0.5)) continue;
      const geometry::Vec3& q = m.coarse_points[j];
      keyed.push_back(
          {{static_cast<long>(std::floor(q.x() / kCell)), static_cast<long>(std::floor(q.y() / kCell)),
            static_cast<long>(std::floor(q.z() / kCell)), normal_bucket(m.coarse_normals[j])},
           static_cast<int>(j)});
    }
    std::sort(keyed.begin(), keyed.end());
    ObjectCells& oc = objects_[o];
    for (const auto& kv : keyed) {
      oc.order.push_back(kv.second);
      oc.points.push_back(m.coarse_points[static_cast<std::size_t>(kv.second)]);
      oc.normals.push_back(m.coarse_normals[static_cast<std::size_t>(kv.second)]);
    }
    const auto same_cell = [&](std::size_t a, std::size_t b) {
      return keyed[a].first[0] == keyed[b].first[0] && keyed[a].first[1] == keyed[b].first[1] &&
             keyed[a].first[2] == keyed[b].first[2];
    };
    for (std::size_t k = 0; k < keyed.size();) {
      std::size_t end = k;
      while (end < keyed.size() && keyed[end].first == keyed[k].first) ++end;
      const bool new_cell = k == 0 || !same_cell(k, k - 1);
      const geometry::Vec3& q = m.coarse_points[static_cast<std::size_t>(keyed[k].second)];
      if (new_cell) {
        const int g = static_cast<int>(oc.groups.size());
        oc.cells.push_back({q, q, g, g});
      }
      Cell& c = oc.cells.back();
      for (std::size_t i = k; i < end; ++i) {
        const geometry::Vec3& p = m.coarse_points[static_cast<std::size_t>(keyed[i].second)];
        c.min = c.min.cwiseMin(p);
        c.max = c.max.cwiseMax(p);
      }
      oc.groups.push_back(make_group(m.coarse_points, m.coarse_normals, oc.order, static_cast<int>(k),
                                     static_cast<int>(end)));
      c.group_end = static_cast<int>(oc.groups.size());
      k = end;
    }
  }
}

namespace {

int cos_bin(double c) {
  return std::clamp(static_cast<int>(std::floor((c + 1.0) * (GeometricIndex::kCosBins / 2.0))), 0,
                    GeometricIndex::kCosBins - 1);
}
int distance_bin(double d) {
  return std::clamp(static_cast<int>(std::floor(d / GeometricIndex::kSignatureBin)), 0,
                    GeometricIndex::kDistanceBins - 1);
}
// The cosine bins that an angle within tol of t can fall in (|acos(c) - t| <= tol: c in
// [cos(min(pi, t + tol)), cos(max(0, t - tol))], widened by 1e-9 beyond any rounding).
std::pair<int, int> cos_bin_range(double t, double tol) {
  const double lo = t + tol >= std::numbers::pi ? -1.0 : std::cos(t + tol) - 1e-9;
  const double hi = t - tol <= 0.0 ? 1.0 : std::cos(t - tol) + 1e-9;
  return {cos_bin(lo), cos_bin(hi)};
}

}  // namespace

std::uint64_t GeometricIndex::angle_mask(double beta, double alpha, double tol) {
  const auto [b0, b1] = cos_bin_range(beta, tol);
  const auto [a0, a1] = cos_bin_range(alpha, tol);
  std::uint64_t mask = 0;
  for (int b = b0; b <= b1; ++b)
    for (int a = a0; a <= a1; ++a) mask |= std::uint64_t{1} << (b * kCosBins + a);
  return mask;
}

const std::uint64_t* GeometricIndex::signature(int object, int point) const {
  const std::size_t slot =
      signature_offset_[static_cast<std::size_t>(object)] + static_cast<std::size_t>(point);
  std::uint64_t* words = signatures_.data() + slot * kDistanceBins;
  std::atomic<std::uint8_t>& state = signature_state_[slot];
  if (state.load(std::memory_order_acquire) == 2) return words;
  std::uint8_t expected = 0;
  const bool mine = state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel);
  thread_local std::vector<std::uint64_t> scratch;
  std::uint64_t* out = words;
  if (!mine) {  // another thread builds it: build a private copy (same bits)
    scratch.assign(kDistanceBins, 0);
    out = scratch.data();
  }
  const ObjectCells& m = objects_[static_cast<std::size_t>(object)];
  const geometry::Vec3& qi = m.coarse_points[static_cast<std::size_t>(point)];
  const Eigen::Vector3d& ni = m.coarse_normals[static_cast<std::size_t>(point)];
  for (std::size_t j = 0; j < m.coarse_points.size(); ++j) {
    if (static_cast<int>(j) == point || !(m.coarse_normals[j].squaredNorm() > 0.5)) continue;
    const Eigen::Vector3d d = m.coarse_points[j] - qi;
    const double len = d.norm();
    const int a = cos_bin(ni.dot(m.coarse_normals[j]));
    if (len > 0.0) {
      out[distance_bin(len)] |= std::uint64_t{1} << (cos_bin(ni.dot(d) / len) * kCosBins + a);
    } else {
      for (int b = 0; b < kCosBins; ++b) out[0] |= std::uint64_t{1} << (b * kCosBins + a);  // u undefined
    }
  }
  if (mine) state.store(2, std::memory_order_release);
  return out;
}

bool GeometricIndex::may_have_pair(int object, int point, double lo, double hi, std::uint64_t mask) const {
  const ObjectCells& m = objects_[static_cast<std::size_t>(object)];
  if (m.coarse_points.empty()) return true;  // not indexed (no normal per coarse point)
  const std::uint64_t* words = signature(object, point);
  const int b0 = distance_bin(std::max(0.0, lo) * (1.0 - 1e-9)), b1 = distance_bin(hi * (1.0 + 1e-9));
  for (int b = b0; b <= b1; ++b)
    if ((words[b] & mask) != 0) return true;
  return false;
}

namespace {

// A fingerprint of the coarse points and normals of every object (64-bit mix of their bytes).
std::uint64_t coarse_fingerprint(const database::Database& db) {
  std::uint64_t h = 0x9e3779b97f4a7c15ull ^ db.objects.size();
  const auto mix = [&h](const double* v, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      std::uint64_t x = 0;
      std::memcpy(&x, v + i, sizeof x);
      h = (h ^ x) * 0x100000001b3ull;
      h ^= h >> 29;
    }
  };
  for (const auto& o : db.objects) {
    h = (h ^ o.model.coarse_points.size()) * 0x100000001b3ull;
    for (const geometry::Vec3& p : o.model.coarse_points) mix(p.data(), 3);
    h = (h ^ o.model.coarse_normals.size()) * 0x100000001b3ull;
    for (const Eigen::Vector3d& n : o.model.coarse_normals) mix(n.data(), 3);
  }
  return h;
}

}  // namespace

std::shared_ptr<const GeometricIndex> shared_geometric_index(const database::Database& db) {
  static std::mutex mutex;
  static std::vector<std::pair<std::uint64_t, std::shared_ptr<const GeometricIndex>>> cache;  // newest last
  constexpr std::size_t kKept = 2;
  const std::uint64_t key = coarse_fingerprint(db);
  const std::lock_guard<std::mutex> lock(mutex);
  for (std::size_t i = 0; i < cache.size(); ++i)
    if (cache[i].first == key) {
      auto hit = cache[i];
      cache.erase(cache.begin() + static_cast<std::ptrdiff_t>(i));
      cache.push_back(hit);
      return hit.second;
    }
  auto index = std::make_shared<const GeometricIndex>(db);
  cache.emplace_back(key, index);
  if (cache.size() > kKept) cache.erase(cache.begin());
  return index;
}

GeometricTripleSampler::GeometricTripleSampler(const GeometricIndex& index, const database::Database& db,
                                               const std::array<geometry::Vec3, 3>& p_in,
                                               const std::array<Eigen::Vector3d, 3>& n_in, double dist_tol,
                                               double normal_tol)
    : index_(index),
      db_(db),
      d01_((p_in[0] - p_in[1]).norm()),
      d02_((p_in[0] - p_in[2]).norm()),
      d12_((p_in[1] - p_in[2]).norm()),
      tol_(dist_tol),
      ntol_(normal_tol),
      a01_(pair_angles(p_in[0], n_in[0], p_in[1], n_in[1])),
      a02_(pair_angles(p_in[0], n_in[0], p_in[2], n_in[2])),
      a12_(pair_angles(p_in[1], n_in[1], p_in[2], n_in[2])) {
  band(d01_, tol_, lo01_, hi01_);
  band(d02_, tol_, lo02_, hi02_);
  band(d12_, tol_, lo12_, hi12_);
  c01_ = cos_bands<CosBands>(a01_, ntol_);
  c02_ = cos_bands<CosBands>(a02_, ntol_);
  c12_ = cos_bands<CosBands>(a12_, ntol_);
  mask01_ = GeometricIndex::angle_mask(a01_[1], a01_[0], ntol_);
  mask02_ = GeometricIndex::angle_mask(a02_[1], a02_[0], ntol_);
  mask12_ = GeometricIndex::angle_mask(a12_[1], a12_[0], ntol_);
}

bool GeometricTripleSampler::pair_matches(const geometry::Vec3& qa, const Eigen::Vector3d& ma,
                                          const geometry::Vec3& qb, const Eigen::Vector3d& mb,
                                          const std::array<double, 3>& target, const CosBands& b) const {
  const double c0 = ma.dot(mb);
  if (c0 < b.lo[0] || c0 > b.hi[0]) return false;
  const Eigen::Vector3d d = qb - qa;
  const double len = d.norm();
  if (len > 0.0) {
    const double c1 = ma.dot(d) / len, c2 = mb.dot(d) / len;
    if (c1 < b.lo[1] || c1 > b.hi[1] || c2 < b.lo[2] || c2 > b.hi[2]) return false;
  }
  return pair_angles_match(pair_angles(qa, ma, qb, mb), target, ntol_);
}

std::optional<CandidateTriple> GeometricTripleSampler::sample(Rng& rng, int& attempts_left) {
  const std::vector<CoarseRef>& firsts = index_.firsts();
  while (attempts_left > 0 && !firsts.empty()) {
    --attempts_left;
    const CoarseRef c = firsts[std::uniform_int_distribution<std::size_t>(0, firsts.size() - 1)(rng)];
    const auto& m = db_.objects[static_cast<std::size_t>(c.object)].model;
    const geometry::Cloud& pts = m.coarse_points;
    const std::vector<Eigen::Vector3d>& nrm = m.coarse_normals;
    const geometry::Vec3& q0 = pts[static_cast<std::size_t>(c.point)];
    const Eigen::Vector3d& m0 = nrm[static_cast<std::size_t>(c.point)];
    // The candidates in point order (the cells visit them in another), so the draw does not depend on
    // the cell layout.
    // No point at the (0, 1) distance and angles: no second candidate (the scan would find none).
    if (!index_.may_have_pair(c.object, c.point, d01_ - tol_, d01_ + tol_, mask01_)) continue;
    second_.clear();
    const auto keep01 = [&](const PointGroup& g) {
      return group_may_match(g, q0, m0, d01_ - tol_, d01_ + tol_, a01_, ntol_);
    };
    index_.for_each_near_band(c.object, q0, d01_ - tol_, d01_ + tol_, keep01,
                              [&](int j, const geometry::Vec3& q, const Eigen::Vector3d& n) {
                                if (in_band((q - q0).squaredNorm(), lo01_, hi01_) &&
                                    distance_matches(q, q0, d01_, tol_) &&
                                    pair_matches(q0, m0, q, n, a01_, c01_))
                                  second_.push_back(j);
                              });
    if (second_.empty()) continue;
    std::sort(second_.begin(), second_.end());
    const int j1 = second_[std::uniform_int_distribution<std::size_t>(0, second_.size() - 1)(rng)];
    const geometry::Vec3& q1 = pts[static_cast<std::size_t>(j1)];
    const Eigen::Vector3d& m1 = nrm[static_cast<std::size_t>(j1)];
    // No point at the (0, 2) distance and angles from the first, or at the (1, 2) ones from the
    // second: no third candidate.
    if (!index_.may_have_pair(c.object, c.point, d02_ - tol_, d02_ + tol_, mask02_) ||
        !index_.may_have_pair(c.object, j1, d12_ - tol_, d12_ + tol_, mask12_))
      continue;
    third_.clear();
    const auto keep012 = [&](const PointGroup& g) {
      return group_may_match(g, q0, m0, d02_ - tol_, d02_ + tol_, a02_, ntol_) &&
             group_may_match(g, q1, m1, d12_ - tol_, d12_ + tol_, a12_, ntol_);
    };
    index_.for_each_near_band(
        c.object, q0, d02_ - tol_, d02_ + tol_, keep012,
        [&](int j, const geometry::Vec3& q, const Eigen::Vector3d& n) {
          if (in_band((q - q0).squaredNorm(), lo02_, hi02_) &&
              in_band((q - q1).squaredNorm(), lo12_, hi12_) && distance_matches(q, q0, d02_, tol_) &&
              distance_matches(q, q1, d12_, tol_) && pair_matches(q0, m0, q, n, a02_, c02_) &&
              pair_matches(q1, m1, q, n, a12_, c12_))
            third_.push_back(j);
        });
    if (third_.empty()) continue;
    std::sort(third_.begin(), third_.end());
    const int j2 = third_[std::uniform_int_distribution<std::size_t>(0, third_.size() - 1)(rng)];
    return CandidateTriple{c.object, {c.point, j1, j2}};
  }
  return std::nullopt;
}

}  // namespace haptoscope::recognition
