#include "core/recognition/batch_ransac.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <queue>
#include <thread>

#include "core/common/rng.hpp"
#include "core/recognition/arun.hpp"
#include "core/recognition/candidate_triples.hpp"
#include "core/recognition/evaluation.hpp"
#include "core/recognition/geometric_triples.hpp"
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

// The prescreen of registration candidates (a project choice, not in the thesis; on when
// registration_candidates > R): each of a triplet's M candidate registrations is scored by Eq 5.1 on
// a fixed subsample of prescreen_points contact points (evenly strided over PC_cum) and the free-space
// points, and the R best become the triplet's registrations, evaluated in full as before.
class Prescreen {
 public:
  Prescreen(const RecognitionParams& params, const EvaluationClouds& full, const EvaluationParams& eval)
      : active_(params.registration_candidates > params.registrations_per_triplet), eval_(eval) {
    if (!active_) return;
    const std::size_t n = full.contact.size();
    const auto m = static_cast<std::size_t>(std::max(1, params.prescreen_points));
    if (n <= m) {
      sub_.assign(full.contact.begin(), full.contact.end());
    } else {
      sub_.reserve(m);
      for (std::size_t i = 0; i < m; ++i) sub_.push_back(full.contact[(i * n) / m]);
    }
    clouds_ = EvaluationClouds{sub_, full.free, full.free_grid};
  }
  [[nodiscard]] bool active() const { return active_; }
  [[nodiscard]] double score(const database::Database& db, int object, const geometry::Pose& T,
                             const HypothesisOps& ops) const {
    return ops.evaluate(db, object, T, clouds_, eval_).log_weight;
  }

 private:
  bool active_;
  EvaluationParams eval_;
  std::vector<geometry::Vec3> sub_;
  EvaluationClouds clouds_;
};

// What an evaluation must beat to matter (a worker thread's view): with keep_per_object = k > 0 the
// k-th best of its object so far (a hypothesis below k others of its object is not among the k best
// of that object, so it is filtered out); else the `keep` best overall (KeepBound).
class ThreadBounds {
 public:
  ThreadBounds(int keep, int keep_per_object, int num_objects)
      : overall_(keep_per_object > 0 ? 0 : keep),
        per_object_(keep_per_object > 0 ? static_cast<std::size_t>(num_objects) : 0,
                    KeepBound(keep_per_object)) {}
  [[nodiscard]] double bound(int object) const {
    return per_object_.empty() ? overall_.bound() : per_object_[static_cast<std::size_t>(object)].bound();
  }
  void add(int object, double log_weight) {
    if (per_object_.empty())
      overall_.add(log_weight);
    else
      per_object_[static_cast<std::size_t>(object)].add(log_weight);
  }

 private:
  KeepBound overall_;
  std::vector<KeepBound> per_object_;
};

// The geometric registrations' inputs (geometric_registrations > 0): every first candidate and the
// input normals (one per contact point).
struct GeometricSearch {
  int count = 0;  // registrations per triplet drawn by geometry (<= R)
  std::shared_ptr<const GeometricIndex> index;  // shared_geometric_index: kept across steps
  const std::vector<Eigen::Vector3d>* normals = nullptr;
};

// Steps 2-4 for one triplet: pruning, R registrations, their evaluation. Appends to `out`.
void run_triplet(int index, const TripletJob& job, const BatchRansacInput& input,
                 const database::Database& db, const RecognitionParams& params,
                 const EvaluationParams& eval_params, const EvaluationClouds& clouds,
                 const Prescreen& prescreen, const GeometricSearch& geometric, const HypothesisOps& ops,
                 std::uint64_t seed, std::vector<Hypothesis>& out, ThreadTimes& times, ThreadBounds& keep) {
  const int num_objects = static_cast<int>(db.objects.size());
  const int R_all = params.registrations_per_triplet;
  const int R = R_all - geometric.count;  // the FPFH-pruned registrations

  // Step 2: pruning — the W nearest database features of each triplet feature, by object.
  auto t0 = Clock::now();
  std::array<std::vector<features::FeatureMatch>, 3> pruned;
  if (R > 0) {
    const std::array<features::Fpfh, 3> queries{*job.features[0], *job.features[1], *job.features[2]};
    std::vector<std::vector<features::FeatureMatch>> matches =
        db.feature_index.nearest(std::span<const features::Fpfh>(queries), params.pruning_neighbours);
    for (int k = 0; k < 3; ++k) pruned[k] = std::move(matches[static_cast<std::size_t>(k)]);
  }
  const PrunedCandidates candidates = bucket_candidates(pruned, num_objects);
  times.pruning += seconds_since(t0);

  // Step 3: triplet registration.
  const geometry::Cloud& cloud = input.contact_cloud;
  const std::array<geometry::Vec3, 3> p_in{cloud[job.points[0]], cloud[job.points[1]], cloud[job.points[2]]};
  TripleSampler sampler(candidates, db, p_in, params.triplet_dist_tol);
  Rng rng(derive_seed(seed, kRegistrationPurpose, static_cast<std::uint64_t>(index)));
  // One registration: draws until a candidate triple gives a non-degenerate fit (object -> world).
  const auto fit_first = [&](auto& triple_sampler, Rng& stream, int& obj) -> std::optional<RigidFit> {
    int attempts_left = kRegistrationAttempts;
    while (std::optional<CandidateTriple> t = triple_sampler.sample(stream, attempts_left)) {
      const geometry::Cloud& coarse = db.objects[static_cast<std::size_t>(t->object)].model.coarse_points;
      const std::array<geometry::Vec3, 3> q_obj{coarse[t->points[0]], coarse[t->points[1]],
                                                coarse[t->points[2]]};
      RigidFit f = fit_rigid_transform(q_obj, p_in);
      if (f.ok()) {
        obj = t->object;
        return f;
      }
    }
    return std::nullopt;
  };
  const auto register_one = [&](int& obj) { return fit_first(sampler, rng, obj); };

  // The registrations to evaluate: R draws (the thesis), or with a prescreen the R best of M draws.
  struct Registration {
    int object = -1;
    geometry::Pose T = geometry::Pose::Identity();
  };
  std::vector<std::optional<Registration>> registrations;
  registrations.reserve(static_cast<std::size_t>(R));
  const int M = prescreen.active() ? std::max(R, params.registration_candidates) : R;
  if (!prescreen.active()) {
    for (int s = 0; s < R; ++s) {
      auto tr = Clock::now();
      int obj = -1;
      const std::optional<RigidFit> fit = register_one(obj);
      times.registration += seconds_since(tr);
      registrations.push_back(fit ? std::optional<Registration>(Registration{obj, fit->T_target_source})
                                  : std::nullopt);
    }
  } else {
    auto tr = Clock::now();
    struct Scored {
      double score;
      int draw;
      Registration reg;
    };
    std::vector<Scored> scored;
    scored.reserve(static_cast<std::size_t>(M));
    double prescreen_s = 0.0;
    for (int s = 0; s < M; ++s) {
      int obj = -1;
      const std::optional<RigidFit> fit = register_one(obj);
      if (!fit) continue;
      auto tp = Clock::now();
      const double score = prescreen.score(db, obj, fit->T_target_source, ops);
      prescreen_s += seconds_since(tp);
      scored.push_back({score, s, {obj, fit->T_target_source}});
    }
    // The R best prescreen scores (ties: the earlier draw), then in draw order.
    const auto better = [](const Scored& a, const Scored& b) {
      return a.score != b.score ? a.score > b.score : a.draw < b.draw;
    };
    const std::size_t take = std::min(scored.size(), static_cast<std::size_t>(R));
    std::partial_sort(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(take), scored.end(),
                      better);
    scored.resize(take);
    std::sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) { return a.draw < b.draw; });
    for (const Scored& sc : scored) registrations.push_back(sc.reg);
    while (static_cast<int>(registrations.size()) < R) registrations.push_back(std::nullopt);
    times.registration += seconds_since(tr) - prescreen_s;
    times.evaluation += prescreen_s;
  }
  if (geometric.count > 0) {  // the geometric registrations, after the FPFH-pruned ones, own stream
    auto tr = Clock::now();
    const std::vector<Eigen::Vector3d>& n = *geometric.normals;
    GeometricTripleSampler geo(*geometric.index, db, p_in,
                               {n[job.points[0]], n[job.points[1]], n[job.points[2]]},
                               params.triplet_dist_tol, params.pair_normal_tolerance);
    Rng geo_rng(derive_seed(seed, kGeometricPurpose, static_cast<std::uint64_t>(index)));
    for (int s = 0; s < geometric.count; ++s) {
      int obj = -1;
      const std::optional<RigidFit> fit = fit_first(geo, geo_rng, obj);
      registrations.push_back(fit ? std::optional<Registration>(Registration{obj, fit->T_target_source})
                                  : std::nullopt);
    }
    times.registration += seconds_since(tr);
  }

  for (int s = 0; s < R_all; ++s) {
    const std::optional<Registration>& reg = registrations[static_cast<std::size_t>(s)];
    if (!reg) {
      ++times.failed;
      continue;
    }
    const int obj = reg->object;

    // Step 4: evaluation of the input against the object (Eq 4.1/4.2, with free space Eq 5.1-5.4).
    auto te = Clock::now();
    Hypothesis h;
    h.id = static_cast<std::int64_t>(index) * R_all + s;
    h.object = obj;
    h.T_world_object = reg->T;
    if (input.keep > 0 || input.keep_per_object > 0) {
      std::optional<Evaluation> ev =
          ops.evaluate_above(db, obj, h.T_world_object, clouds, eval_params, keep.bound(obj));
      if (!ev) {
        ++times.registrations;
        ++times.stopped;
        times.evaluation += seconds_since(te);
        continue;
      }
      h.evaluation = *ev;
      keep.add(obj, h.evaluation.log_weight);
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
  const int geometric_count = std::clamp(params.geometric_registrations, 0, params.registrations_per_triplet);
  if (normals == nullptr && (input.features == nullptr || geometric_count > 0)) {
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

  // Features of the triplet points only (the thesis computes f1..f3), unless passed in or not pruned.
  std::vector<features::Fpfh> own_features;
  if (geometric_count >= params.registrations_per_triplet) {
    // every registration is geometric: no feature is needed
  } else if (input.features != nullptr) {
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
  const Prescreen prescreen(params, clouds, eval_params);
  GeometricSearch geometric;
  if (geometric_count > 0) {
    geometric.count = geometric_count;
    geometric.index = shared_geometric_index(db);
    geometric.normals = normals;
  }
  const int n_jobs = static_cast<int>(jobs.size());
  int n_threads = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  n_threads = std::min(n_threads, n_jobs);
  std::vector<std::vector<Hypothesis>> per_triplet(jobs.size());
  std::vector<ThreadTimes> thread_times(static_cast<std::size_t>(n_threads));
  std::vector<ThreadBounds> keep_bounds(
      static_cast<std::size_t>(n_threads),
      ThreadBounds(input.keep, input.keep_per_object, static_cast<int>(db.objects.size())));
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
      run_triplet(i, jobs[i], input, db, params, eval_params, clouds, prescreen, geometric, ops, seed,
                  per_triplet[i], thread_times[t], keep_bounds[t]);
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
  if (input.keep_per_object > 0) {  // at most keep_per_object per object, best first
    std::vector<int> taken(db.objects.size(), 0);
    std::vector<Hypothesis> limited;
    for (Hypothesis& h : result)
      if (++taken[static_cast<std::size_t>(h.object)] <= input.keep_per_object)
        limited.push_back(std::move(h));
    result = std::move(limited);
  }
  if (input.keep > 0 && result.size() > static_cast<std::size_t>(input.keep))
    result.resize(static_cast<std::size_t>(input.keep));
  return finish();
}

}  // namespace haptoscope::recognition
