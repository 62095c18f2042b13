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
#include <optional>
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

// The first candidates and, per object, its coarse points (with a normal) grouped in cubic cells with
// their bounding boxes, so that the points at a distance in [lo, hi] from a point are found without
// scanning the whole object. Built once per search (~1 ms for 45 objects).
class GeometricIndex {
 public:
  explicit GeometricIndex(const database::Database& db)
      : GeometricIndex(db, geometric_first_candidates(db)) {}
  GeometricIndex(const database::Database& db, std::vector<CoarseRef> firsts);
  [[nodiscard]] const std::vector<CoarseRef>& firsts() const { return firsts_; }
  // Calls f(point index) for every point of `object` at a distance in [lo, hi] from q, and maybe for
  // others near it (a superset: cells whose box reaches the band); the caller tests each.
  template <typename F>
  void for_each_near_band(int object, const geometry::Vec3& q, double lo, double hi, F&& f) const {
    const ObjectCells& oc = objects_[static_cast<std::size_t>(object)];
    // Squared bounds widened by a relative 1e-9 (beyond any rounding), as the callers' exact tests decide.
    const double hi_sq = hi * hi * (1.0 + 1e-9), lo_sq = lo > 0.0 ? lo * lo * (1.0 - 1e-9) : -1.0;
    for (const Cell& c : oc.cells) {
      const Eigen::Vector3d below = (c.min - q).cwiseMax(0.0), above = (q - c.max).cwiseMax(0.0);
      if ((below + above).squaredNorm() > hi_sq) continue;  // the box's nearest point is beyond hi
      if ((q - c.min).cwiseAbs().cwiseMax((q - c.max).cwiseAbs()).squaredNorm() < lo_sq)
        continue;  // farthest < lo
      for (int k = c.begin; k < c.end; ++k) f(oc.order[static_cast<std::size_t>(k)]);
    }
  }

 private:
  struct Cell {
    Eigen::Vector3d min, max;  // bounding box of the cell's points
    int begin = 0, end = 0;    // range of `order`
  };
  struct ObjectCells {
    std::vector<int> order;  // point indices, grouped by cell
    std::vector<Cell> cells;
  };
  std::vector<CoarseRef> firsts_;
  std::vector<ObjectCells> objects_;
};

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
};

}  // namespace haptoscope::recognition
