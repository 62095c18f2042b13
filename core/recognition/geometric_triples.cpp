#include "core/recognition/geometric_triples.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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

GeometricIndex::GeometricIndex(const database::Database& db, std::vector<CoarseRef> firsts)
    : firsts_(std::move(firsts)), objects_(db.objects.size()) {
  constexpr double kCell = 0.02;  // m: cell edge (a project choice; the shells are 2 triplet_dist_tol wide)
  for (std::size_t o = 0; o < db.objects.size(); ++o) {
    const auto& m = db.objects[o].model;
    if (m.coarse_normals.size() != m.coarse_points.size()) continue;
    std::vector<std::pair<std::array<long, 3>, int>> keyed;
    for (std::size_t j = 0; j < m.coarse_points.size(); ++j) {
      if (!(m.coarse_normals[j].squaredNorm() > 0.5)) continue;
      const geometry::Vec3& q = m.coarse_points[j];
      keyed.push_back(
          {{static_cast<long>(std::floor(q.x() / kCell)), static_cast<long>(std::floor(q.y() / kCell)),
            static_cast<long>(std::floor(q.z() / kCell))},
           static_cast<int>(j)});
    }
    std::sort(keyed.begin(), keyed.end());
    ObjectCells& oc = objects_[o];
    for (std::size_t k = 0; k < keyed.size(); ++k) {
      const geometry::Vec3& q = m.coarse_points[static_cast<std::size_t>(keyed[k].second)];
      if (k == 0 || keyed[k].first != keyed[k - 1].first)
        oc.cells.push_back({q, q, static_cast<int>(k), static_cast<int>(k)});
      Cell& c = oc.cells.back();
      c.min = c.min.cwiseMin(q);
      c.max = c.max.cwiseMax(q);
      c.end = static_cast<int>(k) + 1;
      oc.order.push_back(keyed[k].second);
    }
  }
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
    second_.clear();
    index_.for_each_near_band(c.object, q0, d01_ - tol_, d01_ + tol_, [&](int j) {
      const geometry::Vec3& q = pts[static_cast<std::size_t>(j)];
      if (in_band((q - q0).squaredNorm(), lo01_, hi01_) && distance_matches(q, q0, d01_, tol_) &&
          pair_matches(q0, m0, q, nrm[static_cast<std::size_t>(j)], a01_, c01_))
        second_.push_back(j);
    });
    if (second_.empty()) continue;
    std::sort(second_.begin(), second_.end());
    const int j1 = second_[std::uniform_int_distribution<std::size_t>(0, second_.size() - 1)(rng)];
    const geometry::Vec3& q1 = pts[static_cast<std::size_t>(j1)];
    const Eigen::Vector3d& m1 = nrm[static_cast<std::size_t>(j1)];
    third_.clear();
    index_.for_each_near_band(c.object, q0, d02_ - tol_, d02_ + tol_, [&](int j) {
      const geometry::Vec3& q = pts[static_cast<std::size_t>(j)];
      if (in_band((q - q0).squaredNorm(), lo02_, hi02_) && in_band((q - q1).squaredNorm(), lo12_, hi12_) &&
          distance_matches(q, q0, d02_, tol_) && distance_matches(q, q1, d12_, tol_) &&
          pair_matches(q0, m0, q, nrm[static_cast<std::size_t>(j)], a02_, c02_) &&
          pair_matches(q1, m1, q, nrm[static_cast<std::size_t>(j)], a12_, c12_))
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
