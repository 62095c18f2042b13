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
#include "core/recognition/geometric_triples.hpp"
#include "core/recognition/hypothesis_ops.hpp"
#include "core/recognition/hypothesis_state.hpp"
#include "core/recognition/triplet_sampling.hpp"

namespace haptoscope::parts {
namespace {

namespace rec = recognition;

constexpr int kRegistrationAttempts = 32;  // first candidates tried per registration (as Batch RANSAC)

}  // namespace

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
  const rec::GeometricIndex geometric_index(parts);
  if (geometric_index.firsts().empty()) return finish();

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
    rec::GeometricTripleSampler sampler(geometric_index, parts, p, n, tol, ntol);
    Rng rng(derive_seed(seed, rec::kRegistrationPurpose, static_cast<std::uint64_t>(index)));
    std::priority_queue<double, std::vector<double>, std::greater<>> best;  // the `keep` best log weights
    auto& out = per_triplet[static_cast<std::size_t>(index)];
    out.reserve(static_cast<std::size_t>(R));
    for (int s = 0; s < R; ++s) {
      std::optional<rec::RigidFit> fit;
      int part = -1;
      int attempts_left = kRegistrationAttempts;
      while (!fit) {
        const std::optional<rec::CandidateTriple> c = sampler.sample(rng, attempts_left);
        if (!c) break;
        part = c->object;
        const auto& m = parts.objects[static_cast<std::size_t>(part)].model;
        const std::array<geometry::Vec3, 3> q{m.coarse_points[static_cast<std::size_t>(c->points[0])],
                                              m.coarse_points[static_cast<std::size_t>(c->points[1])],
                                              m.coarse_points[static_cast<std::size_t>(c->points[2])]};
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
