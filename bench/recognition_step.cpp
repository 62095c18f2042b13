// Recognition step speed (issue 4 §5): static BRICPSF with free space, thesis parameters (np = 100,
// N = 15, R = 200, W = 3000), the default 45-object database, a 40-step underwater session.
// Budget: median step <= 250 ms, p95 <= 500 ms on this 2-core machine.
//
// Baseline in the same run: the same algorithm (the same recognizer code, session, seeds and
// parameters) with the per-hypothesis components swapped for the stock PCL parts the thesis used,
// through recognition::HypothesisOps: pcl::KdTreeFLANN nearest-point queries for the evaluation of
// every hypothesis (Eq 5.1, every contact and free-space point) and one pcl::IterativeClosestPoint per
// hypothesis (its result limited to the maximum pose change like the lean ICP). Feature estimation,
// pruning, triplet registration and the mapping are the same code on both sides. The baseline runs on
// a prefix of the session (--baseline-steps, default all 40: ~45 s; the thesis took 19-80 s per step) and the
// ratio compares the same steps.
//
//   bench_recognition_step [--steps N] [--baseline-steps K] [--object NAME] [--seed S]
//                          [--objects M] [--ours-only] [--dump FILE] [--db DB] [--session FILE]
//                          [--check-identical] [--icp-stats] [--set name=value]...
//
// --db / --session use an existing database / session file instead of the cached build / a new
// recording (--steps then caps the steps run).
// --set applies a recognition parameter (as `haptoscope run --set`) to both sides, e.g.
// --set geometric_registrations=200.
// --icp-stats runs ours once more with every ICP iteration traced and prints iterations, pose change
// and point motion per iteration, correspondence distances, and what other stopping rules would save.
// --dump writes our ranked hypotheses of every step (id, object, log weight and pose as exact hex
// floats) to FILE: two builds that must give identical results are compared with `cmp`.
//
// The database is built once and cached in <build>/bench_cache/ under a name keyed by the manifest's
// hash and object count (an existing file is updated incrementally: unchanged objects are skipped).

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "core/assets/manifest.hpp"
#include "core/database/database.hpp"
#include "core/database/database_build.hpp"
#include "core/engine/session_params.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/recognition/hypothesis_ops.hpp"
#include "core/recognition/mapping_params_for.hpp"
#include "core/recognition/recognizer.hpp"
#include "core/recording/recorder.hpp"
#include "core/session/session_store.hpp"

namespace {

using namespace haptoscope;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// CPU seconds of the whole process (both worker threads): robust to other load on the machine.
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

[[noreturn]] void die(const std::string& message) {
  std::fprintf(stderr, "bench_recognition_step: %s\n", message.c_str());
  std::exit(1);
}

std::string fnv1a_hex(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ---- the baseline: stock PCL parts behind recognition::HypothesisOps ----
using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

class PclOps final : public recognition::HypothesisOps {
 public:
  explicit PclOps(const database::Database& db) {
    for (const database::DatabaseObject& o : db.objects) {
      PclCloud::Ptr cloud(new PclCloud);
      for (const geometry::Vec3& p : o.model.fine_points) cloud->push_back(to_pcl(p));
      auto flann = std::make_unique<pcl::KdTreeFLANN<pcl::PointXYZ>>();
      flann->setInputCloud(cloud);
      pcl::search::KdTree<pcl::PointXYZ>::Ptr search(new pcl::search::KdTree<pcl::PointXYZ>);
      search->setInputCloud(cloud);
      objects_.push_back({cloud, std::move(flann), search});
    }
  }

  recognition::Evaluation evaluate(const database::Database& /*db*/, int object, const geometry::Pose& T,
                                   const recognition::EvaluationClouds& clouds,
                                   const recognition::EvaluationParams& params) const override {
    const pcl::KdTreeFLANN<pcl::PointXYZ>& tree = *objects_[static_cast<std::size_t>(object)].flann;
    std::vector<int> index(1);
    std::vector<float> sq(1);
    // Every contact and free-space point (clouds.free_grid is ours, not the thesis'), Eq 5.1 as ours.
    return recognition::evaluate_with(T, clouds.contact, clouds.free, params, [&](const geometry::Vec3& p) {
      if (tree.nearestKSearch(to_pcl(p), 1, index, sq) < 1) return std::numeric_limits<double>::infinity();
      return std::sqrt(static_cast<double>(sq[0]));
    });
  }

  recognition::IcpResult refine(const database::Database& /*db*/, int object,
                                std::span<const geometry::Vec3> source_world, const geometry::Pose& T_initial,
                                const recognition::IcpParams& params) const override {
    const Object& o = objects_[static_cast<std::size_t>(object)];
    recognition::IcpResult result;
    result.T_world_object = T_initial;
    if (source_world.empty() || o.cloud->empty()) return result;
    // The source in the object frame at the initial pose; PCL aligns it onto the object's fine cloud.
    const geometry::Pose T_object_world = T_initial.inverse(Eigen::Isometry);
    PclCloud::Ptr source(new PclCloud);
    for (const geometry::Vec3& p : source_world) source->push_back(to_pcl(T_object_world * p));
    pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    icp.setInputSource(source);
    icp.setInputTarget(o.cloud);
    icp.setSearchMethodTarget(o.search, true);  // the object's tree, built once (kind to the baseline)
    icp.setMaximumIterations(params.max_iterations);
    icp.setMaxCorrespondenceDistance(params.max_correspondence_distance);
    // Our rule stops when no point moved more than params.convergence (icp.hpp); PCL's nearest rule
    // stops when an iteration's translation is below it (|t|^2 <= epsilon) and its rotation angle
    // below about sqrt(2 epsilon) (cos >= 1 - epsilon).
    icp.setTransformationEpsilon(params.convergence * params.convergence);
    PclCloud aligned;
    icp.align(aligned);
    // F maps the object-frame source onto the object: T_object_world' = F T_object_world, so
    // T_world_object' = T_initial F^-1; the change D = F^-1 is limited afterwards (PCL has no hook
    // per iteration).
    geometry::Pose F = geometry::Pose::Identity();
    F.matrix() = icp.getFinalTransformation().cast<double>();
    geometry::Pose D = F.inverse(Eigen::Isometry);
    result.limited = recognition::clamp_pose_change(D, params);
    result.T_world_object = T_initial * D;
    result.correction = result.T_world_object * T_object_world;
    result.converged = icp.hasConverged();
    result.rmse = std::sqrt(std::max(0.0, icp.getFitnessScore(params.max_correspondence_distance)));
    return result;
  }

 private:
  struct Object {
    PclCloud::Ptr cloud;
    std::unique_ptr<pcl::KdTreeFLANN<pcl::PointXYZ>> flann;
    pcl::search::KdTree<pcl::PointXYZ>::Ptr search;
  };
  static pcl::PointXYZ to_pcl(const geometry::Vec3& p) {
    return {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
  }
  std::vector<Object> objects_;
};

// The production components without this bench's optimisations (every free-space point visited, every
// evaluation complete): --check-identical runs it and compares the ranked results bit for bit.
class ReferenceOps final : public recognition::HypothesisOps {
 public:
  recognition::Evaluation evaluate(const database::Database& db, int object, const geometry::Pose& T,
                                   const recognition::EvaluationClouds& clouds,
                                   const recognition::EvaluationParams& params) const override {
    return recognition::evaluate(T, clouds.contact, clouds.free,
                                 db.objects[static_cast<std::size_t>(object)].model.distance_field, params);
  }
  recognition::IcpResult refine(const database::Database& db, int object,
                                std::span<const geometry::Vec3> source_world, const geometry::Pose& T_initial,
                                const recognition::IcpParams& params) const override {
    return recognition::align_icp(source_world, db.objects[static_cast<std::size_t>(object)].fine_tree,
                                  T_initial, params);
  }
};

double percentile(std::vector<double> v, double q);

// The production components with every ICP call traced (--icp-stats): iterations, per-iteration pose
// change, correspondences; what other stopping thresholds would have saved on the same trajectories.
class TracingOps final : public recognition::HypothesisOps {
 public:
  recognition::Evaluation evaluate(const database::Database& db, int object, const geometry::Pose& T,
                                   const recognition::EvaluationClouds& clouds,
                                   const recognition::EvaluationParams& params) const override {
    return recognition::field_ops().evaluate(db, object, T, clouds, params);
  }
  std::optional<recognition::Evaluation> evaluate_above(const database::Database& db, int object,
                                                        const geometry::Pose& T,
                                                        const recognition::EvaluationClouds& clouds,
                                                        const recognition::EvaluationParams& params,
                                                        double bound) const override {
    return recognition::field_ops().evaluate_above(db, object, T, clouds, params, bound);
  }
  recognition::IcpResult refine(const database::Database& db, int object,
                                std::span<const geometry::Vec3> source_world, const geometry::Pose& T_initial,
                                const recognition::IcpParams& params) const override {
    std::vector<recognition::IcpIterationTrace> trace;
    recognition::IcpResult r = recognition::align_icp(
        source_world, db.objects[static_cast<std::size_t>(object)].fine_tree, T_initial, params, &trace);
    const std::lock_guard lock(mutex_);
    calls_.push_back({std::move(trace), r.converged, r.limited, params.max_iterations});
    return r;
  }

  void print() const {
    const std::lock_guard lock(mutex_);
    std::size_t iterations = 0, converged = 0, limited = 0, at_max = 0, queries = 0, pairs = 0, same = 0;
    std::vector<double> last_t, last_r;
    for (const Call& c : calls_) {
      iterations += c.trace.size();
      converged += c.converged ? 1 : 0;
      limited += c.limited ? 1 : 0;
      if (static_cast<int>(c.trace.size()) == c.max_iterations && !c.converged) {
        ++at_max;
        last_t.push_back(c.trace.back().step_translation);
        last_r.push_back(c.trace.back().step_rotation);
      }
      for (const recognition::IcpIterationTrace& t : c.trace) {
        queries += static_cast<std::size_t>(t.queries);
        pairs += static_cast<std::size_t>(t.pairs);
        same += t.same_nearest ? 1 : 0;
      }
    }
    std::printf(
        "\nICP calls %zu, iterations %zu (%.1f per call), converged %zu, limited %zu, at max iterations %zu "
        "(%.1f %%)\n",
        calls_.size(), iterations, static_cast<double>(iterations) / std::max<std::size_t>(1, calls_.size()),
        converged, limited, at_max,
        100.0 * static_cast<double>(at_max) / std::max<std::size_t>(1, calls_.size()));
    std::printf(
        "  queries %zu, within max correspondence distance %.1f %%, iterations with unchanged nearest points "
        "%.1f %%\n",
        queries, 100.0 * static_cast<double>(pairs) / std::max<std::size_t>(1, queries),
        100.0 * static_cast<double>(same) / std::max<std::size_t>(1, iterations));
    const auto pct = [](std::vector<double> v, double q) { return percentile(std::move(v), q); };
    std::printf(
        "  last step of the calls at max iterations: translation p10/p50/p90 %.2g / %.2g / %.2g mm, "
        "rotation %.2g / %.2g / %.2g deg\n",
        1e3 * pct(last_t, 0.1), 1e3 * pct(last_t, 0.5), 1e3 * pct(last_t, 0.9), 57.2958 * pct(last_r, 0.1),
        57.2958 * pct(last_r, 0.5), 57.2958 * pct(last_r, 0.9));
    std::size_t within[4] = {0, 0, 0, 0};
    for (const Call& c : calls_)
      for (const recognition::IcpIterationTrace& t : c.trace)
        for (int b = 0; b < 4; ++b) within[b] += static_cast<std::size_t>(t.within[b]);
    std::printf("  queries with nearest point within 2 / 5 / 10 / 20 mm: %.1f / %.1f / %.1f / %.1f %%\n",
                100.0 * within[0] / queries, 100.0 * within[1] / queries, 100.0 * within[2] / queries,
                100.0 * within[3] / queries);
    for (const double motion : {2e-5, 5e-5, 1e-4, 2e-4}) {
      std::size_t run = 0, stopped = 0;
      for (const Call& c : calls_) {
        std::size_t k = 0;
        while (k < c.trace.size())
          if (c.trace[k++].max_point_motion < motion) {
            ++stopped;
            break;
          }
        run += k;
      }
      std::printf("  stop when no point moved more than %.3g mm: %zu iterations (%.1f %%), %zu calls stop\n",
                  1e3 * motion, run, 100.0 * static_cast<double>(run) / std::max<std::size_t>(1, iterations),
                  stopped);
    }
    const double thresholds[][2] = {{1e-6, 1e-6},     {1e-5, 1.745e-5}, {5e-5, 8.73e-5},
                                    {1e-4, 1.745e-4}, {2e-4, 3.49e-4},  {5e-4, 8.73e-4}};
    for (const auto& th : thresholds) {
      std::size_t run = 0, stopped = 0, stopped_limited = 0;
      for (const Call& c : calls_) {
        std::size_t k = 0;
        bool stop = false;
        while (k < c.trace.size()) {
          const recognition::IcpIterationTrace& t = c.trace[k++];
          if (t.step_translation < th[0] && t.step_rotation < th[1]) {
            stop = true;
            stopped_limited += t.limited ? 1 : 0;
            break;
          }
        }
        run += k;
        stopped += stop ? 1 : 0;
      }
      std::printf(
          "  stop below %.3g mm / %.3g deg: %zu iterations (%.1f %% of the traced), %zu calls stop (%zu on "
          "the limit)\n",
          1e3 * th[0], 57.2958 * th[1], run,
          100.0 * static_cast<double>(run) / std::max<std::size_t>(1, iterations), stopped, stopped_limited);
    }
  }

 private:
  struct Call {
    std::vector<recognition::IcpIterationTrace> trace;
    bool converged, limited;
    int max_iterations;
  };
  mutable std::mutex mutex_;
  mutable std::vector<Call> calls_;
};

// ---- figures ----
struct StepFigures {
  int step = 0;
  bool valid = true;
  std::size_t contact_points = 0, free_points = 0;
  double mapping_ms = 0.0, free_space_ms = 0.0, recognition_ms = 0.0, total_ms = 0.0;
  double recognition_cpu_ms = 0.0;  // process CPU of the recognizer step (both threads)
  recognition::StageTimes stages;
  std::string top1;
  std::vector<recognition::Hypothesis> ranked;
};

double percentile(std::vector<double> v, double q) {  // nearest rank
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

std::vector<double> totals(const std::vector<StepFigures>& steps, std::size_t n) {
  std::vector<double> v;
  for (std::size_t i = 0; i < std::min(n, steps.size()); ++i) v.push_back(steps[i].total_ms);
  return v;
}

struct StageMeans {
  double features = 0, pruning = 0, ransac = 0, icp = 0, evaluation = 0, free_space = 0, mapping = 0,
         total = 0;
};
StageMeans stage_means(const std::vector<StepFigures>& steps, std::size_t n) {
  StageMeans m;
  n = std::min(n, steps.size());
  if (n == 0) return m;
  for (std::size_t i = 0; i < n; ++i) {
    const StepFigures& s = steps[i];
    m.features += s.stages.features_ms;
    m.pruning += s.stages.pruning_ms;
    m.ransac += s.stages.ransac_ms;
    m.icp += s.stages.icp_ms;
    m.evaluation += s.stages.evaluation_ms;
    m.free_space += s.free_space_ms;
    m.mapping += s.mapping_ms;
    m.total += s.total_ms;
  }
  const double k = 1.0 / static_cast<double>(n);
  for (double* x :
       {&m.features, &m.pruning, &m.ransac, &m.icp, &m.evaluation, &m.free_space, &m.mapping, &m.total})
    *x *= k;
  return m;
}

void print_stages(const char* label, const StageMeans& m) {
  std::printf(
      "  %-9s features %8.1f  pruning %8.1f  RANSAC %8.1f  ICP %8.1f  evaluation %9.1f  free space %6.1f  "
      "(mapping %6.1f, step %9.1f)\n",
      label, m.features, m.pruning, m.ransac, m.icp, m.evaluation, m.free_space, m.mapping, m.total);
}

std::vector<StepFigures> run(const session::Session& session, const std::vector<mapping::StepMaps>& maps,
                             const database::Database& db, const recognition::RecognitionParams& params,
                             const recognition::HypothesisOps& ops, std::size_t steps, const char* label,
                             std::FILE* dump = nullptr) {
  auto recognizer =
      recognition::make_recognizer(recognition::Method::bricpsf, db, params, session.metadata.seed, ops);
  std::vector<StepFigures> out;
  for (std::size_t k = 0; k < steps; ++k) {
    const mapping::StepMaps& m = maps[k];
    recognition::StepInput input;
    input.step = static_cast<int>(k);
    input.valid = m.valid;
    input.contact_cloud = &m.cumulative_cloud;
    input.free_cloud = &m.free_space_cloud;
    input.normals = &m.cumulative_normals;  // as the engine passes them
    input.boundary = &m.cumulative_boundary;
    const double c0 = process_cpu_ms();
    const auto t0 = Clock::now();
    recognition::StepOutput o = recognizer->step(input, nullptr);
    StepFigures f;
    f.recognition_ms = ms_since(t0);
    f.recognition_cpu_ms = process_cpu_ms() - c0;
    f.step = static_cast<int>(k);
    f.valid = m.valid;
    f.contact_points = m.cumulative_cloud.size();
    f.free_points = m.free_space_cloud.size();
    f.mapping_ms = m.fusion_ms + m.octomap_ms + m.free_cloud_ms;
    f.free_space_ms = m.octomap_ms + m.free_cloud_ms;
    f.total_ms = f.mapping_ms + f.recognition_ms;
    f.stages = o.times;
    f.top1 = o.ranked.empty()
                 ? "(none)"
                 : db.objects[static_cast<std::size_t>(o.ranked.front().hypothesis.object)].info.name;
    std::printf("  %-8s step %2zu  %4zu contact %5zu free  %9.1f ms wall  %9.1f ms CPU  top-1 %s\n", label, k,
                f.contact_points, f.free_points, f.total_ms, f.recognition_cpu_ms + f.mapping_ms,
                f.top1.c_str());
    std::fflush(stdout);
    for (const recognition::TrackedHypothesis& t : o.ranked) f.ranked.push_back(t.hypothesis);
    out.push_back(f);
    if (dump != nullptr)
      for (std::size_t r = 0; r < o.ranked.size(); ++r) {
        const recognition::Hypothesis& h = o.ranked[r].hypothesis;
        std::fprintf(dump, "step %zu rank %zu id %lld object %d log_weight %a weight %a pose", k, r,
                     static_cast<long long>(h.id), h.object, h.evaluation.log_weight, h.evaluation.weight);
        for (int i = 0; i < 16; ++i) std::fprintf(dump, " %a", h.T_world_object.matrix()(i / 4, i % 4));
        std::fprintf(dump, "\n");
      }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t steps = 40, baseline_steps = 40, objects = 45;
  std::string object = "mug";
  std::uint64_t seed = 7;
  bool ours_only = false;
  std::string dump_path, db_override, session_override;
  bool check_identical = false, icp_stats = false;
  recognition::RecognitionParams params;  // the thesis' values, then the --set assignments
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) die(a + ": expected a value");
      return argv[++i];
    };
    if (a == "--steps")
      steps = std::strtoul(value().c_str(), nullptr, 10);
    else if (a == "--baseline-steps")
      baseline_steps = std::strtoul(value().c_str(), nullptr, 10);
    else if (a == "--objects")
      objects = std::strtoul(value().c_str(), nullptr, 10);
    else if (a == "--object")
      object = value();
    else if (a == "--seed")
      seed = std::strtoull(value().c_str(), nullptr, 10);
    else if (a == "--ours-only")
      ours_only = true;
    else if (a == "--dump")
      dump_path = value();
    else if (a == "--icp-stats")
      icp_stats = true;
    else if (a == "--check-identical")
      check_identical = true;
    else if (a == "--db")
      db_override = value();
    else if (a == "--session")
      session_override = value();
    else if (a == "--set") {
      if (Status st = recognition::set_param(params, value()); !st) die("--set: " + st.error().message);
    } else
      die("unknown argument " + a + " (see the header of bench/recognition_step.cpp)");
  }
  if (steps == 0) die("--steps: expected >= 1");
  baseline_steps = ours_only ? 0 : std::min(baseline_steps, steps);
  double load[1] = {0.0};
  if (getloadavg(load, 1) == 1) std::printf("machine load average at start: %.2f\n", load[0]);

  // The database: the first `objects` of the default manifest, cached by manifest hash.
  const std::string manifest_path = assets::default_manifest_path();
  const fs::path cache = HAPTOSCOPE_BENCH_CACHE;
  fs::create_directories(cache);
  std::string db_path = db_override;
  if (db_path.empty()) {
    auto inputs = database::inputs_from_manifest(manifest_path);
    if (!inputs) die(inputs.error().message);
    if (inputs->size() > objects) inputs->resize(objects);
    const std::string key = fnv1a_hex(read_file(manifest_path) + "\n" + std::to_string(inputs->size()));
    db_path = (cache / ("objects_" + std::to_string(inputs->size()) + "_" + key + ".hdb")).string();
    const auto tb = Clock::now();
    auto built =
        database::build_database(*inputs, database::DatabaseParams{}, db_path, database::BuildOptions{});
    if (!built) die(built.error().message);
    std::printf("database: %s (%zu objects: %zu built, %zu unchanged, %zu failed) in %.1f s\n",
                db_path.c_str(), built->objects.size(), built->built, built->unchanged, built->failed,
                ms_since(tb) / 1e3);
  }
  auto db = database::load_database(db_path);
  if (!db) die(db.error().message);
  if (!db_override.empty()) std::printf("database: %s (%zu objects)\n", db_path.c_str(), db->objects.size());

  // The session: recorded with a fixed seed through core/recording.
  std::string session_path = session_override;
  if (session_path.empty()) {
    auto manifest = assets::load_manifest(manifest_path);
    if (!manifest) die(manifest.error().message);
    auto entry = assets::find_object(*manifest, object);
    if (!entry) die(entry.error().message);
    recording::RecordOptions ro;
    ro.mesh_path = entry->file;
    if (!sim::parse_units(entry->units, ro.mesh_options.units))
      die(entry->name + ": bad units in the manifest");
    ro.mesh_options.fit_max_length = entry->fit_max_length;
    ro.object_name = entry->name;
    ro.preset = "underwater";
    ro.strategy = recording::Strategy::wuc;
    ro.steps = static_cast<int>(steps);
    ro.seed = seed;
    ro.out_path = (cache / ("session_" + object + "_underwater_" + std::to_string(steps) + "_seed" +
                            std::to_string(seed) + ".hsession"))
                      .string();
    ro.overwrite = true;
    const auto tr = Clock::now();
    auto recorded = recording::record_session(ro);
    if (!recorded) die(recorded.error().message);
    session_path = ro.out_path;
    std::printf("session: recorded in %.1f s\n", ms_since(tr) / 1e3);
  }
  auto session = session::read_session(session_path);
  if (!session) die(session.error().message);
  steps = std::min(steps, session->steps.size());
  baseline_steps = std::min(baseline_steps, steps);
  int valid = 0;
  for (const session::Step& s : session->steps) valid += s.valid ? 1 : 0;
  std::printf("session: %s (%s, %s, %s), %zu steps (%d valid), seed %llu; running %zu steps\n",
              session_path.c_str(), session->metadata.object.c_str(), session->metadata.preset.c_str(),
              session->metadata.strategy.c_str(), session->steps.size(), valid,
              static_cast<unsigned long long>(session->metadata.seed), steps);
  // As the engine (`haptoscope run`): the session-dependent defaults resolved (sigma_eef from the preset).
  params = engine::effective_params(params, recognition::Method::bricpsf, session->metadata);

  std::printf(
      "parameters: np = %d, N = %d, R = %d, W = %d, free space %s, ICP at most %d iterations, stop at %.3g "
      "mm "
      "point motion, params hash %s\n",
      params.num_hypotheses, params.num_triplets, params.registrations_per_triplet, params.pruning_neighbours,
      params.use_free_space ? "on" : "off", params.icp_max_iterations, 1e3 * params.icp_convergence,
      recognition::params_hash(params).c_str());

  // The maps of every step (mapping is the same code on both sides and is timed per step).
  mapping::SessionMapper mapper(session->sensors, recognition::mapping_params_for(params));
  std::vector<mapping::StepMaps> maps;
  for (const session::Step& s : session->steps) maps.push_back(mapper.add(s));

  std::printf("\nours (DistanceField evaluation with free-space culling, lean ICP):\n");
  std::FILE* dump = dump_path.empty() ? nullptr : std::fopen(dump_path.c_str(), "w");
  if (!dump_path.empty() && dump == nullptr) die(dump_path + ": cannot open for writing");
  const std::vector<StepFigures> ours =
      run(*session, maps, *db, params, recognition::field_ops(), steps, "ours", dump);
  if (dump != nullptr) std::fclose(dump);

  if (icp_stats) {
    std::printf("\ntraced (the production components, every ICP iteration recorded):\n");
    const TracingOps tracing;
    (void)run(*session, maps, *db, params, tracing, steps, "traced");
    tracing.print();
  }

  if (check_identical) {
    std::printf("\nreference (the same components without culling and early stops):\n");
    const ReferenceOps reference_ops;
    const std::vector<StepFigures> ref = run(*session, maps, *db, params, reference_ops, steps, "ref");
    std::size_t differing = 0;
    for (std::size_t k = 0; k < steps; ++k) {
      const auto& a = ours[k].ranked;
      const auto& b = ref[k].ranked;
      bool same = a.size() == b.size();
      for (std::size_t i = 0; same && i < a.size(); ++i)
        same = a[i].id == b[i].id && a[i].object == b[i].object &&
               a[i].evaluation.log_weight == b[i].evaluation.log_weight &&
               a[i].evaluation.weight == b[i].evaluation.weight &&
               a[i].T_world_object.matrix() == b[i].T_world_object.matrix();
      differing += same ? 0 : 1;
    }
    std::printf("results identical to the reference on %zu of %zu steps%s\n", steps - differing, steps,
                differing == 0 ? " (bit for bit: ids, objects, weights, poses)" : "  MISMATCH");
  }

  std::vector<StepFigures> base;
  if (baseline_steps > 0) {
    const auto tp = Clock::now();
    const PclOps pcl_ops(*db);
    std::printf(
        "\nbaseline (pcl::KdTreeFLANN evaluation, pcl::IterativeClosestPoint; trees built in %.1f s), "
        "steps 0-%zu:\n",
        ms_since(tp) / 1e3, baseline_steps - 1);
    base = run(*session, maps, *db, params, pcl_ops, baseline_steps, "baseline");
  }

  // Summary.
  const std::vector<double> all = totals(ours, steps);
  const double median = percentile(all, 0.5), p95 = percentile(all, 0.95);
  std::printf(
      "\nours, %zu steps: median %.1f ms (budget <= 250) %s, p95 %.1f ms (budget <= 500) %s, max %.1f ms\n",
      all.size(), median, median <= 250.0 ? "OK" : "OVER", p95, p95 <= 500.0 ? "OK" : "OVER",
      percentile(all, 1.0));
  std::vector<double> cpu;
  for (const StepFigures& f : ours) cpu.push_back(f.recognition_cpu_ms + f.mapping_ms);
  std::printf(
      "ours, %zu steps, process CPU per step (both threads; wall >= CPU / 2 on 2 cores): median %.1f ms, p95 "
      "%.1f ms\n",
      cpu.size(), percentile(cpu, 0.5), percentile(cpu, 0.95));
  std::printf(
      "stage means per step (ms; features and free space wall, the others thread wall time summed over the 2 "
      "worker threads, inflated when the machine is loaded):\n");
  print_stages("ours", stage_means(ours, steps));
  if (!base.empty()) {
    const std::size_t n = base.size();
    const std::vector<double> ob = totals(ours, n), bb = totals(base, n);
    double so = 0.0, sb = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      so += ob[i];
      sb += bb[i];
    }
    std::printf("same steps 0-%zu:\n", n - 1);
    print_stages("ours", stage_means(ours, n));
    print_stages("baseline", stage_means(base, n));
    double co = 0.0, cb = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      co += ours[i].recognition_cpu_ms + ours[i].mapping_ms;
      cb += base[i].recognition_cpu_ms + base[i].mapping_ms;
    }
    std::printf("baseline/ours, steps 0-%zu, process CPU: %.1f / %.1f s = %.1fx\n", n - 1, cb / 1e3, co / 1e3,
                cb / co);
    std::printf(
        "baseline/ours, steps 0-%zu: median %.1f / %.1f ms = %.1fx, total %.1f / %.1f s = %.1fx "
        "(target >= 10x) %s\n",
        n - 1, percentile(bb, 0.5), percentile(ob, 0.5), percentile(bb, 0.5) / percentile(ob, 0.5), sb / 1e3,
        so / 1e3, sb / so, sb / so >= 10.0 ? "OK" : "UNDER");
    int same_top1 = 0;
    for (std::size_t i = 0; i < n; ++i) same_top1 += ours[i].top1 == base[i].top1 ? 1 : 0;
    std::printf(
        "top-1 object equal on %d of %zu steps (the baseline's exact float distances and PCL ICP "
        "differ slightly from ours)\n",
        same_top1, n);
  }
  if (getloadavg(load, 1) == 1) std::printf("machine load average at the end: %.2f\n", load[0]);
  return 0;
}
