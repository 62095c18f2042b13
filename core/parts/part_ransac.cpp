#include "core/parts/part_ransac.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <queue>

#include "core/common/rng.hpp"
#include "core/recognition/arun.hpp"
#include "core/recognition/batch_ransac.hpp"
#include "core/recognition/hypothesis_ops.hpp"
#include "core/recognition/hypothesis_state.hpp"
#include "core/recognition/triplet_sampling.hpp"

namespace haptoscope::parts {
namespace {

namespace rec = recognition;

constexpr int kRegistrationAttempts = 32;  // first candidates tried per registration (as Batch RANSAC)

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

bool angles_match(const std::array<double, 3>& a, const std::array<double, 3>& b, double tol) {
  return std::abs(a[0] - b[0]) <= tol && std::abs(a[1] - b[1]) <= tol && std::abs(a[2] - b[2]) <= tol;
}

// One candidate point of a part that passed the pair tests.
struct Candidate {
  int part = -1, point = -1;
};

}  // namespace

std::array<double, 3> pair_angles(const geometry::Vec3& p_a, const Eigen::Vector3d& n_a,
                                  const geometry::Vec3& p_b, const Eigen::Vector3d& n_b) {
  const Eigen::Vector3d d = p_b - p_a;
  const double len = d.norm();
  const Eigen::Vector3d u = len > 0.0 ? Eigen::Vector3d(d / len) : Eigen::Vector3d::UnitX();
  return {angle(n_a, n_b), angle(n_a, u), angle(n_b, u)};
}

std::vector<rec::Hypothesis> part_ransac(const PartRansacInput& input, const database::Database& parts,
                                         const rec::RecognitionParams& params, const PartSearchParams& search,
                                         std::uint64_t seed, const std::atomic<bool>* cancel,
                                         PartRansacStats* stats) {
  PartRansacStats st;
  std::vector<rec::Hypothesis> result;
  const auto finish = [&] {
    if (stats != nullptr) *stats = st;
    return std::move(result);
  };
  const geometry::Cloud& cloud = input.points;
  if (cloud.size() < 3 || input.normals.size() != cloud.size() || parts.objects.empty() ||
      params.num_triplets <= 0 || params.registrations_per_triplet <= 0)
    return finish();
  std::vector<int> eligible;
  for (std::size_t i = 0; i < cloud.size(); ++i)
    if (input.normals[i].allFinite() && input.normals[i].squaredNorm() > 0.5)
      eligible.push_back(static_cast<int>(i));

  // Every sparse point of every part (with a normal) is a first candidate.
  std::vector<Candidate> firsts;
  for (std::size_t o = 0; o < parts.objects.size(); ++o) {
    const auto& m = parts.objects[o].model;
    if (m.coarse_normals.size() != m.coarse_points.size()) continue;
    for (std::size_t j = 0; j < m.coarse_points.size(); ++j)
      if (m.coarse_normals[j].squaredNorm() > 0.5)
        firsts.push_back({static_cast<int>(o), static_cast<int>(j)});
  }
  if (firsts.empty()) return finish();

  // Step 1: triplets, one seeded stream each (as Batch RANSAC).
  std::vector<rec::Triplet> triplets;
  for (int i = 0; i < params.num_triplets; ++i) {
    Rng rng(derive_seed(seed, rec::kTripletPurpose, static_cast<std::uint64_t>(i)));
    if (auto t = rec::sample_triplet(cloud, eligible, params.triplet_min_dist, rng)) triplets.push_back(*t);
  }
  st.triplets = static_cast<int>(triplets.size());
  if (triplets.empty()) return finish();

  const geometry::Cloud no_free;
  const rec::EvaluationParams ep = rec::evaluation_params(params);
  rec::EvaluationClouds clouds{cloud, {}, nullptr};
  geometry::PointGrid free_grid;
  if (params.use_free_space && !input.free_cloud.empty()) {
    clouds.free = input.free_cloud;
    free_grid = geometry::PointGrid(input.free_cloud, rec::free_grid_cell(params.res_free));
    clouds.free_grid = &free_grid;
  }
  const rec::HypothesisOps& ops = rec::field_ops();
  const int R = params.registrations_per_triplet;
  const double tol = params.triplet_dist_tol, ntol = search.normal_tolerance;
  std::vector<std::vector<rec::Hypothesis>> per_triplet(triplets.size());
  std::vector<int> failed(triplets.size(), 0);

  const auto run_triplet = [&](int index) {
    const rec::Triplet& t = triplets[static_cast<std::size_t>(index)];
    const std::array<geometry::Vec3, 3> p{cloud[t[0]], cloud[t[1]], cloud[t[2]]};
    const std::array<Eigen::Vector3d, 3> n{input.normals[t[0]], input.normals[t[1]], input.normals[t[2]]};
    const double d01 = (p[0] - p[1]).norm(), d02 = (p[0] - p[2]).norm(), d12 = (p[1] - p[2]).norm();
    const auto a01 = pair_angles(p[0], n[0], p[1], n[1]), a02 = pair_angles(p[0], n[0], p[2], n[2]),
               a12 = pair_angles(p[1], n[1], p[2], n[2]);
    Rng rng(derive_seed(seed, rec::kRegistrationPurpose, static_cast<std::uint64_t>(index)));
    std::uniform_int_distribution<std::size_t> pick_first(0, firsts.size() - 1);
    std::vector<int> second, third;
    std::priority_queue<double, std::vector<double>, std::greater<>> best;  // the `keep` best log weights
    auto& out = per_triplet[static_cast<std::size_t>(index)];
    out.reserve(static_cast<std::size_t>(R));
    for (int s = 0; s < R; ++s) {
      std::optional<rec::RigidFit> fit;
      int part = -1;
      for (int attempt = 0; attempt < kRegistrationAttempts && !fit; ++attempt) {
        const Candidate c = firsts[pick_first(rng)];
        part = c.part;
        const auto& m = parts.objects[static_cast<std::size_t>(part)].model;
        const geometry::Vec3& q0 = m.coarse_points[static_cast<std::size_t>(c.point)];
        const Eigen::Vector3d& m0 = m.coarse_normals[static_cast<std::size_t>(c.point)];
        // Step 3 with the pair test: distance (§4) and the point-pair angles of the normals.
        second.clear();
        for (std::size_t j = 0; j < m.coarse_points.size(); ++j) {
          const double d = (m.coarse_points[j] - q0).norm();
          if (std::abs(d - d01) > tol) continue;
          if (angles_match(pair_angles(q0, m0, m.coarse_points[j], m.coarse_normals[j]), a01, ntol))
            second.push_back(static_cast<int>(j));
        }
        if (second.empty()) continue;
        const int j1 = second[std::uniform_int_distribution<std::size_t>(0, second.size() - 1)(rng)];
        const geometry::Vec3& q1 = m.coarse_points[static_cast<std::size_t>(j1)];
        const Eigen::Vector3d& m1 = m.coarse_normals[static_cast<std::size_t>(j1)];
        third.clear();
        for (std::size_t j = 0; j < m.coarse_points.size(); ++j) {
          const geometry::Vec3& q = m.coarse_points[j];
          if (std::abs((q - q0).norm() - d02) > tol || std::abs((q - q1).norm() - d12) > tol) continue;
          if (angles_match(pair_angles(q0, m0, q, m.coarse_normals[j]), a02, ntol) &&
              angles_match(pair_angles(q1, m1, q, m.coarse_normals[j]), a12, ntol))
            third.push_back(static_cast<int>(j));
        }
        if (third.empty()) continue;
        const int j2 = third[std::uniform_int_distribution<std::size_t>(0, third.size() - 1)(rng)];
        const std::array<geometry::Vec3, 3> q{q0, q1, m.coarse_points[static_cast<std::size_t>(j2)]};
        rec::RigidFit f = rec::fit_rigid_transform(q, p);  // part -> world (Arun)
        if (f.ok()) fit = f;
      }
      if (!fit) {
        ++failed[static_cast<std::size_t>(index)];
        continue;
      }
      rec::Hypothesis h;
      h.id = static_cast<std::int64_t>(index) * R + s;
      h.object = part;
      h.T_world_object = fit->T_target_source;
      // Eq 5.1; with `keep`, an evaluation certainly below the triplet's `keep` best so far stops early
      // (it cannot be among the `keep` best of the run; per triplet, so independent of the threads).
      if (input.keep > 0) {
        const double bound = best.size() == static_cast<std::size_t>(input.keep)
                                 ? best.top()
                                 : -std::numeric_limits<double>::infinity();
        std::optional<rec::Evaluation> ev =
            ops.evaluate_above(parts, part, h.T_world_object, clouds, ep, bound);
        if (!ev) continue;
        h.evaluation = *ev;
        best.push(h.evaluation.log_weight);
        if (best.size() > static_cast<std::size_t>(input.keep)) best.pop();
      } else {
        h.evaluation = ops.evaluate(parts, part, h.T_world_object, clouds, ep);
      }
      h.origin = rec::HypothesisOrigin::ransac;
      h.triplet = index;
      h.sample = s;
      out.push_back(h);
    }
  };
  rec::detail::parallel_for(static_cast<int>(triplets.size()), cancel, run_triplet);

  for (std::size_t i = 0; i < per_triplet.size(); ++i) {
    st.failed += failed[i];
    st.registrations += static_cast<int>(per_triplet[i].size());
    result.insert(result.end(), per_triplet[i].begin(), per_triplet[i].end());
  }
  std::sort(result.begin(), result.end(), rec::ranks_before);  // step 5: best first
  if (input.keep > 0 && result.size() > static_cast<std::size_t>(input.keep))
    result.resize(static_cast<std::size_t>(input.keep));
  return finish();
}

}  // namespace haptoscope::parts
