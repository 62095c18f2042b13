#include "core/recognition/batch_ransac.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <queue>
#include <thread>

#include "core/common/rng.hpp"
#include "core/recognition/arun.hpp"
#include "core/recognition/evaluation.hpp"
#include "core/recognition/hypothesis_ops.hpp"
#include "core/recognition/triplet_sampling.hpp"

namespace haptoscope::recognition {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Attempts per registration sample before it counts as failed (§4.3 step 3, bounded).
constexpr int kRegistrationAttempts = 32;

struct TripletJob {
  Triplet points{};
  std::array<const features::Fpfh*, 3> features{};
};

struct ThreadTimes {
  double pruning = 0.0, registration = 0.0, evaluation = 0.0;
  int registrations = 0, failed = 0, processed = 0, stopped = 0;
};

// The `keep` best log weights a worker thread has evaluated so far: a hypothesis below the worst of
// them is below `keep` others, so it cannot be among the `keep` best of the whole run.
class KeepBound {
 public:
  explicit KeepBound(int keep) : keep_(static_cast<std::size_t>(std::max(0, keep))) {}
  [[nodiscard]] double bound() const {
    return keep_ > 0 && best_.size() == keep_ ? best_.top() : -std::numeric_limits<double>::infinity();
  }
  void add(double log_weight) {
    if (keep_ == 0) return;
    best_.push(log_weight);
    if (best_.size() > keep_) best_.pop();
  }

 private:
  std::size_t keep_;
  std::priority_queue<double, std::vector<double>, std::greater<>> best_;  // min-heap
};

// A cheap necessary condition for |sqrt(sq) - d| <= tol on the squared distance (no square root):
// sq within [(d - tol)^2, (d + tol)^2] widened by a relative 1e-9, far beyond the rounding of either
// side, so every candidate the exact test accepts passes it (the exact test still decides).
class DistanceBand {
 public:
  DistanceBand(double d, double tol) {
    const double lo = std::max(0.0, d - tol), hi = d + tol;
    lo_sq_ = lo * lo * (1.0 - 1e-9);
    hi_sq_ = hi * hi * (1.0 + 1e-9);
  }
  [[nodiscard]] bool may_match(double sq) const { return sq >= lo_sq_ && sq <= hi_sq_; }

 private:
  double lo_sq_ = 0.0, hi_sq_ = 0.0;
};

// Steps 2-4 for one triplet: pruning, R registrations, their evaluation. Appends to `out`.
void run_triplet(int index, const TripletJob& job, const BatchRansacInput& input,
                 const database::Database& db, const RecognitionParams& params,
                 const EvaluationParams& eval_params, const EvaluationClouds& clouds,
                 const HypothesisOps& ops, std::uint64_t seed, std::vector<Hypothesis>& out,
                 ThreadTimes& times, KeepBound& keep) {
  const int num_objects = static_cast<int>(db.objects.size());
  const int R = params.registrations_per_triplet;

  // Step 2: pruning — the W nearest database features of each triplet feature, grouped by object.
  auto t0 = Clock::now();
  std::array<std::vector<features::FeatureMatch>, 3> pruned;
  std::array<std::vector<std::vector<int>>, 3> by_object;  // [k][object] -> coarse point indices
  const std::array<features::Fpfh, 3> queries{*job.features[0], *job.features[1], *job.features[2]};
  std::vector<std::vector<features::FeatureMatch>> matches =
      db.feature_index.nearest(std::span<const features::Fpfh>(queries), params.pruning_neighbours);
  for (int k = 0; k < 3; ++k) {
    pruned[k] = std::move(matches[static_cast<std::size_t>(k)]);
    by_object[k].assign(num_objects, {});
    for (const features::FeatureMatch& m : pruned[k]) by_object[k][m.ref.object].push_back(m.ref.point);
  }
  // First candidates whose object also occurs in the second and third sets.
  std::vector<int> firsts;
  firsts.reserve(pruned[0].size());
  for (int j = 0; j < static_cast<int>(pruned[0].size()); ++j) {
    const int obj = pruned[0][j].ref.object;
    if (!by_object[1][obj].empty() && !by_object[2][obj].empty()) firsts.push_back(j);
  }
  times.pruning += seconds_since(t0);

  // Step 3: triplet registration.
  const geometry::Cloud& cloud = input.contact_cloud;
  const std::array<geometry::Vec3, 3> p_in{cloud[job.points[0]], cloud[job.points[1]], cloud[job.points[2]]};
  const double d01 = (p_in[0] - p_in[1]).norm(), d02 = (p_in[0] - p_in[2]).norm(),
               d12 = (p_in[1] - p_in[2]).norm();
  const double tol = params.triplet_dist_tol;
  const DistanceBand band01(d01, tol), band02(d02, tol), band12(d12, tol);

  Rng rng(derive_seed(seed, kRegistrationPurpose, static_cast<std::uint64_t>(index)));
  std::vector<int> second, third;
  for (int s = 0; s < R; ++s) {
    auto tr = Clock::now();
    std::optional<RigidFit> fit;
    int obj = -1;
    for (int attempt = 0; attempt < kRegistrationAttempts && !firsts.empty(); ++attempt) {
      const features::FeatureRef& r1 =
          pruned[0][firsts[std::uniform_int_distribution<std::size_t>(0, firsts.size() - 1)(rng)]].ref;
      obj = r1.object;
      const geometry::Cloud& coarse = db.objects[obj].model.coarse_points;
      const geometry::Vec3& q1 = coarse[r1.point];
      second.clear();
      for (const int j : by_object[1][obj])
        if (band01.may_match((coarse[j] - q1).squaredNorm()) &&
            std::abs((coarse[j] - q1).norm() - d01) <= tol)
          second.push_back(j);
      if (second.empty()) continue;
      const geometry::Vec3& q2 =
          coarse[second[std::uniform_int_distribution<std::size_t>(0, second.size() - 1)(rng)]];
      third.clear();
      for (const int j : by_object[2][obj])
        if (band02.may_match((coarse[j] - q1).squaredNorm()) &&
            band12.may_match((coarse[j] - q2).squaredNorm()) &&
            std::abs((coarse[j] - q1).norm() - d02) <= tol && std::abs((coarse[j] - q2).norm() - d12) <= tol)
          third.push_back(j);
      if (third.empty()) continue;
      const geometry::Vec3& q3 =
          coarse[third[std::uniform_int_distribution<std::size_t>(0, third.size() - 1)(rng)]];
      const std::array<geometry::Vec3, 3> q_obj{q1, q2, q3};
      RigidFit f = fit_rigid_transform(q_obj, p_in);  // object -> world
      if (f.ok()) {
        fit = f;
        break;
      }
    }
    times.registration += seconds_since(tr);
    if (!fit) {
      ++times.failed;
      continue;
    }

    // Step 4: evaluation of the input against the object (Eq 4.1/4.2, with free space Eq 5.1-5.4).
    auto te = Clock::now();
    Hypothesis h;
    h.id = static_cast<std::int64_t>(index) * R + s;
    h.object = obj;
    h.T_world_object = fit->T_target_source;
    if (input.keep > 0) {
      std::optional<Evaluation> ev =
          ops.evaluate_above(db, obj, h.T_world_object, clouds, eval_params, keep.bound());
      if (!ev) {
        ++times.registrations;
        ++times.stopped;
        times.evaluation += seconds_since(te);
        continue;
      }
      h.evaluation = *ev;
      keep.add(h.evaluation.log_weight);
    } else {
      h.evaluation = ops.evaluate(db, obj, h.T_world_object, clouds, eval_params);
    }
    h.origin = HypothesisOrigin::ransac;
    h.triplet = index;
    h.sample = s;
    out.push_back(h);
    ++times.registrations;
    times.evaluation += seconds_since(te);
  }
  ++times.processed;
}

bool is_zero(const Eigen::Vector3d& n) { return !(n.squaredNorm() > 0.0) || !n.allFinite(); }
bool is_zero(const features::Fpfh& f) {
  return std::all_of(f.begin(), f.end(), [](float v) { return v == 0.0f; });
}

}  // namespace

std::vector<Eigen::Vector3d> input_normals(const geometry::Cloud& cloud, const RecognitionParams& params,
                                           const geometry::Cloud& viewpoints) {
  return features::estimate_normals(cloud, params.normal_radius, viewpoints);
}

InputFeatures input_features(const geometry::Cloud& cloud, const RecognitionParams& params,
                             const geometry::Cloud& viewpoints) {
  InputFeatures out;
  out.normals = input_normals(cloud, params, viewpoints);
  out.features = features::compute_fpfh(cloud, out.normals, params.feature_radius);
  return out;
}

std::vector<Hypothesis> batch_ransac(const BatchRansacInput& input, const database::Database& db,
                                     const RecognitionParams& params, std::uint64_t seed,
                                     const std::atomic<bool>* cancel, BatchRansacStats* stats, int threads) {
  const auto t_start = Clock::now();
  BatchRansacStats st;
  std::vector<Hypothesis> result;
  const geometry::Cloud& cloud = input.contact_cloud;
  const std::size_t n_points = cloud.size();
  const auto finish = [&] {
    st.total_s = seconds_since(t_start);
    if (stats != nullptr) *stats = st;
    return std::move(result);
  };
  if (db.objects.empty() || db.feature_index.size() == 0) {
    st.message = "the database has no objects or no features";
    return finish();
  }
  if (params.num_triplets <= 0 || params.registrations_per_triplet <= 0 || params.pruning_neighbours <= 0) {
    st.message = "num_triplets, registrations_per_triplet and pruning_neighbours must be > 0";
    return finish();
  }
  if (n_points < 3) {
    st.message = "fewer than 3 input points";
    return finish();
  }
  const auto size_ok = [&](std::size_t n) { return n == n_points; };
  if ((input.normals != nullptr && !size_ok(input.normals->size())) ||
      (input.features != nullptr && !size_ok(input.features->size())) ||
      (input.boundary != nullptr && !size_ok(input.boundary->size()))) {
    st.message = "normals, features and boundary must have one entry per contact point";
    return finish();
  }

  // Normals (needed for the FPFH support and to tell which points may be triplet members).
  auto t_feat = Clock::now();
  std::vector<Eigen::Vector3d> own_normals;
  const std::vector<Eigen::Vector3d>* normals = input.normals;
  if (normals == nullptr && input.features == nullptr) {
    own_normals =
        input_normals(cloud, params, input.viewpoints != nullptr ? *input.viewpoints : geometry::Cloud{});
    normals = &own_normals;
  }
  std::vector<int> eligible;
  eligible.reserve(n_points);
  for (std::size_t i = 0; i < n_points; ++i) {
    if (input.boundary != nullptr && (*input.boundary)[i] != 0) continue;
    if (normals != nullptr && is_zero((*normals)[i])) continue;
    if (input.features != nullptr && is_zero((*input.features)[i])) continue;
    eligible.push_back(static_cast<int>(i));
  }
  st.eligible_points = static_cast<int>(eligible.size());

  // Step 1: triplet sampling, one seeded stream per triplet.
  const int N = params.num_triplets;
  std::vector<TripletJob> jobs;
  for (int i = 0; i < N; ++i) {
    Rng rng(derive_seed(seed, kTripletPurpose, static_cast<std::uint64_t>(i)));
    if (auto t = sample_triplet(cloud, eligible, params.triplet_min_dist, rng)) jobs.push_back({*t, {}});
  }
  st.triplets_sampled = static_cast<int>(jobs.size());
  if (jobs.empty()) {
    st.message = eligible.size() < 3 ? "fewer than 3 eligible input points (boundary or without a normal)"
                                     : "no 3 eligible input points pairwise farther than triplet_min_dist";
    st.features_s = seconds_since(t_feat);
    return finish();
  }
  if (st.triplets_sampled < N) st.message = "fewer triplets than num_triplets could be sampled";

  // Features of the triplet points only (the thesis computes f1..f3), unless passed in.
  std::vector<features::Fpfh> own_features;
  if (input.features != nullptr) {
    for (TripletJob& j : jobs)
      for (int k = 0; k < 3; ++k) j.features[k] = &(*input.features)[j.points[k]];
  } else {
    std::vector<int> query;
    for (const TripletJob& j : jobs) query.insert(query.end(), j.points.begin(), j.points.end());
    std::sort(query.begin(), query.end());
    query.erase(std::unique(query.begin(), query.end()), query.end());
    const int fpfh_threads = threads > 0 ? threads : 0;
    own_features = features::compute_fpfh(cloud, *normals, params.feature_radius, query, fpfh_threads);
    for (TripletJob& j : jobs)
      for (int k = 0; k < 3; ++k) {
        const auto pos = std::lower_bound(query.begin(), query.end(), j.points[k]) - query.begin();
        j.features[k] = &own_features[static_cast<std::size_t>(pos)];
      }
  }
  st.features_s = seconds_since(t_feat);

  // Steps 2-4 per triplet on worker threads; results merged in triplet order.
  const EvaluationParams eval_params = evaluation_params(params);
  const HypothesisOps& ops = input.ops != nullptr ? *input.ops : field_ops();
  EvaluationClouds clouds{cloud, {}, nullptr};
  geometry::PointGrid free_grid;
  if (params.use_free_space) {
    clouds.free = input.free_cloud;
    free_grid = geometry::PointGrid(input.free_cloud, free_grid_cell(params.res_free));
    clouds.free_grid = &free_grid;
  }
  const int n_jobs = static_cast<int>(jobs.size());
  int n_threads = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  n_threads = std::min(n_threads, n_jobs);
  std::vector<std::vector<Hypothesis>> per_triplet(jobs.size());
  std::vector<ThreadTimes> thread_times(static_cast<std::size_t>(n_threads));
  std::vector<KeepBound> keep_bounds(static_cast<std::size_t>(n_threads), KeepBound(input.keep));
  std::atomic<int> next{0};
  std::atomic<bool> was_cancelled{false};
  const auto worker = [&](int t) {
    for (;;) {
      if (cancel != nullptr && cancel->load(std::memory_order_relaxed)) {
        was_cancelled = true;
        return;
      }
      const int i = next.fetch_add(1);
      if (i >= n_jobs) return;
      per_triplet[i].reserve(static_cast<std::size_t>(params.registrations_per_triplet));
      run_triplet(i, jobs[i], input, db, params, eval_params, clouds, ops, seed, per_triplet[i],
                  thread_times[t], keep_bounds[t]);
    }
  };
  if (n_threads <= 1) {
    worker(0);
  } else {
    std::vector<std::jthread> pool;
    for (int t = 0; t < n_threads; ++t) pool.emplace_back(worker, t);
  }
  for (const ThreadTimes& tt : thread_times) {
    st.pruning_s += tt.pruning;
    st.registration_s += tt.registration;
    st.evaluation_s += tt.evaluation;
    st.registrations += tt.registrations;
    st.failed_registrations += tt.failed;
    st.triplets_processed += tt.processed;
    st.evaluations_stopped += tt.stopped;
  }
  st.cancelled = was_cancelled.load();

  // Step 5: all hypotheses, best first.
  std::size_t total = 0;
  for (const auto& v : per_triplet) total += v.size();
  result.reserve(total);
  for (auto& v : per_triplet) result.insert(result.end(), v.begin(), v.end());
  std::sort(result.begin(), result.end(), ranks_before);
  if (input.keep > 0 && result.size() > static_cast<std::size_t>(input.keep))
    result.resize(static_cast<std::size_t>(input.keep));
  return finish();
}

}  // namespace haptoscope::recognition
