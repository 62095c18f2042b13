#pragma once
// Triplet registration candidates chosen by geometry instead of FPFH pruning (a project choice, not in
// the thesis; docs/parts.md "Diagnosis", docs/accuracy.md session 6). Every coarse database point with
// a normal is a first candidate (W = all, no feature index); the second and third candidates must
// match the input triplet's pairwise distances within dist_tol (METHOD.md §4 step 3) and the
// point-pair angles of the normals within normal_tol: angle(n_a, n_b), angle(n_a, d_ab), angle(n_b,
// d_ab) of every pair, the input's normals the pads' normals, the database's its coarse normals. The
// region filters (core/parts/part_ransac) and Batch RANSAC (`geometric_registrations`) share it.

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "core/common/rng.hpp"
#include "core/database/database.hpp"
#include "core/geometry/pose.hpp"
#include "core/recognition/candidate_triples.hpp"

namespace haptoscope::recognition {

// The three point-pair angles of (p_a, n_a) -> (p_b, n_b): angle(n_a, n_b), angle(n_a, u), angle(n_b, u)
// with u = (p_b - p_a) / |p_b - p_a| (rad, in [0, pi]; u = x when the points coincide).
[[nodiscard]] std::array<double, 3> pair_angles(const geometry::Vec3& p_a, const Eigen::Vector3d& n_a,
                                                const geometry::Vec3& p_b, const Eigen::Vector3d& n_b);
// Each of the three angles of `a` within tol of `b`'s.
[[nodiscard]] bool pair_angles_match(const std::array<double, 3>& a, const std::array<double, 3>& b,
                                     double tol);

// A first candidate: a coarse point of a database object.
struct CoarseRef {
  int object = -1, point = -1;
};
// Every coarse point with a unit normal of every object (object order, then point order); objects
// without one normal per coarse point are left out.
[[nodiscard]] std::vector<CoarseRef> geometric_first_candidates(const database::Database& db);

// acos within 1e-4 rad of std::acos on [-1, 1] (Abramowitz & Stegun 4.4.45, |error| <= 5e-5; the
// argument is clamped): for the conservative group tests only, never for a decision.
[[nodiscard]] double fast_acos(double x);

// A group of an object's coarse points (one cell, one normal direction): every point lies within
// `radius` of `center` and every unit normal within `spread` rad of the unit `axis`.
struct PointGroup {
  Eigen::Vector3d center = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ();
  double radius = 0.0, spread = 0.0;
  int begin = 0, end = 0;  // range of the object's point order
};
// False only when no point (p, n) of the group can lie at a distance in [lo, hi] from q with the pair
// angles pair_angles(q, m, p, n) each within tol of `target` (a necessary test, by the triangle
// inequality on the sphere of directions, widened by 1e-3 rad beyond fast_acos's error): a group
// it rejects holds no point the exact tests would accept. m: a unit normal.
[[nodiscard]] bool group_may_match(const PointGroup& g, const geometry::Vec3& q, const Eigen::Vector3d& m,
                                   double lo, double hi, const std::array<double, 3>& target, double tol);

// The first candidates and, per object, its coarse points (with a normal) grouped in cubic cells with
// their bounding boxes, so that the points at a distance in [lo, hi] from a point are found without
// scanning the whole object; within a cell the points are split by the dominant axis of their normal
// into PointGroups, so that the points whose pair angles cannot match are skipped by the group.
// Built once per search (a few ms for 45 objects).
class GeometricIndex {
 public:
  explicit GeometricIndex(const database::Database& db)
      : GeometricIndex(db, geometric_first_candidates(db)) {}
  GeometricIndex(const database::Database& db, std::vector<CoarseRef> firsts);
  [[nodiscard]] const std::vector<CoarseRef>& firsts() const { return firsts_; }
  // Calls f(point index, point, normal) for every point of `object` at a distance in [lo, hi] from q,
  // and maybe for others near it (a superset: cells whose box reaches the band); the caller tests
  // each. The point and normal are copies of the database's (contiguous, in the index's order).
  template <typename F>
  void for_each_near_band(int object, const geometry::Vec3& q, double lo, double hi, F&& f) const {
    for_each_near_band(
        object, q, lo, hi, [](const PointGroup&) { return true; }, std::forward<F>(f));
  }
  // The same, skipping the groups for which keep(group) is false (group_may_match).
  template <typename Keep, typename F>
  void for_each_near_band(int object, const geometry::Vec3& q, double lo, double hi, Keep&& keep,
                          F&& f) const {
    const ObjectCells& oc = objects_[static_cast<std::size_t>(object)];
    // Squared bounds widened by a relative 1e-9 (beyond any rounding), as the callers' exact tests decide.
    const double hi_sq = hi * hi * (1.0 + 1e-9), lo_sq = lo > 0.0 ? lo * lo * (1.0 - 1e-9) : -1.0;
    for (const Cell& c : oc.cells) {
      const Eigen::Vector3d below = (c.min - q).cwiseMax(0.0), above = (q - c.max).cwiseMax(0.0);
      if ((below + above).squaredNorm() > hi_sq) continue;  // the box's nearest point is beyond hi
      if ((q - c.min).cwiseAbs().cwiseMax((q - c.max).cwiseAbs()).squaredNorm() < lo_sq)
        continue;  // farthest < lo
      for (int g = c.group_begin; g < c.group_end; ++g) {
        const PointGroup& pg = oc.groups[static_cast<std::size_t>(g)];
        if (!keep(pg)) continue;
        for (int k = pg.begin; k < pg.end; ++k) {
          const auto u = static_cast<std::size_t>(k);
          f(oc.order[u], oc.points[u], oc.normals[u]);
        }
      }
    }
  }
  // Pair signatures (a necessary test before a first candidate's distance-band scan): per coarse point
  // i of an object, one bit per (distance bin of kSignatureBin m, bin of cos angle(n_i, u), bin of cos
  // angle(n_i, n_j)) that some other point j of the object occupies (u = (p_j - p_i) / |p_j - p_i|;
  // kCosBins equal bins of the cosine in [-1, 1]). Built for a point on its first query (one scan of
  // its object, thread-safe) and kept, so an index that lives across the steps of a run pays it once.
  static constexpr double kSignatureBin = 0.005;  // m
  static constexpr int kDistanceBins = 64, kCosBins = 8;
  // The bits of the (angle(n_i, u), angle(n_i, n_j)) cosine ranges that angles within tol of
  // (beta, alpha) can reach (for may_have_pair).
  [[nodiscard]] static std::uint64_t angle_mask(double beta, double alpha, double tol);
  // False only when no point j of the object has |p_j - p_i| in [lo, hi] with both cosine bins in
  // `mask`: the first candidate (object, point) then has no second candidate.
  [[nodiscard]] bool may_have_pair(int object, int point, double lo, double hi, std::uint64_t mask) const;
  // The groups of `object` (for tests).
  [[nodiscard]] const std::vector<PointGroup>& groups(int object) const {
    return objects_[static_cast<std::size_t>(object)].groups;
  }

 private:
  struct Cell {
    Eigen::Vector3d min, max;            // bounding box of the cell's points
    int group_begin = 0, group_end = 0;  // range of `groups`
  };
  struct ObjectCells {
    std::vector<int> order;                // point indices, grouped by cell, then by group
    std::vector<geometry::Vec3> points;    // the points in `order`
    std::vector<Eigen::Vector3d> normals;  // their normals
    std::vector<Cell> cells;
    std::vector<PointGroup> groups;
    geometry::Cloud coarse_points;                // the object's coarse points and normals (copies,
    std::vector<Eigen::Vector3d> coarse_normals;  // point order; empty: the object is not indexed)
  };
  std::vector<CoarseRef> firsts_;
  std::vector<ObjectCells> objects_;
  // Signatures: kDistanceBins words per coarse point, at signature_offset_[object] + point.
  [[nodiscard]] const std::uint64_t* signature(int object, int point) const;
  std::vector<std::size_t> signature_offset_;
  mutable std::vector<std::uint64_t> signatures_;
  mutable std::unique_ptr<std::atomic<std::uint8_t>[]> signature_state_;  // 0 none, 1 building, 2 ready
};

// The GeometricIndex of `db`, kept across calls (the last two databases, told apart by a fingerprint of
// their coarse points and normals, not by address): the pair signatures built for one step serve the
// next. Thread-safe.
[[nodiscard]] std::shared_ptr<const GeometricIndex> shared_geometric_index(const database::Database& db);

// Draws candidate triples for one input triplet (p_in, n_in; world) by geometry. One draw: a first
// candidate uniformly among index.firsts(), a second uniformly among its object's coarse points at distance
// |p0 - p1| (+- dist_tol) whose pair angles with the first match the input pair's (+- normal_tol), a
// third uniformly among those matching both the first and the second; a draw whose second or third
// set is empty starts again. Each draw costs one of `attempts_left`; nullopt when none is left (or
// there is no first candidate). The caller may spend the rest on further draws (a degenerate fit).
class GeometricTripleSampler {
 public:
  GeometricTripleSampler(const GeometricIndex& index, const database::Database& db,
                         const std::array<geometry::Vec3, 3>& p_in,
                         const std::array<Eigen::Vector3d, 3>& n_in, double dist_tol, double normal_tol);
  [[nodiscard]] std::optional<CandidateTriple> sample(Rng& rng, int& attempts_left);

 private:
  const GeometricIndex& index_;
  const database::Database& db_;
  double d01_, d02_, d12_, tol_, ntol_;
  double lo01_, hi01_, lo02_, hi02_, lo12_, hi12_;  // squared-distance bands (a cheap necessary test)
  std::array<double, 3> a01_{}, a02_{}, a12_{};     // the input pairs' angles
  // The cosine ranges those angles allow (a cheap necessary test before the exact one, no acos).
  struct CosBands {
    std::array<double, 3> lo{}, hi{};
  };
  CosBands c01_, c02_, c12_;
  [[nodiscard]] bool pair_matches(const geometry::Vec3& qa, const Eigen::Vector3d& ma,
                                  const geometry::Vec3& qb, const Eigen::Vector3d& mb,
                                  const std::array<double, 3>& target, const CosBands& bands) const;
  std::vector<int> second_, third_;
  std::uint64_t mask01_ = 0, mask02_ = 0, mask12_ = 0;  // GeometricIndex::angle_mask of the pairs
};

}  // namespace haptoscope::recognition
