// Accuracy curves of recognition by parts (issue 6 targets, docs/parts.md "Accuracy"): for each
// recorded session with ground truth, step by step as `haptoscope run --method parts` runs it
// (parts::PartsRecognizer over the session's PC_cum / PC_free and cumulative edges), the ground truth
// of every region (parts::region_truth: the true part, the rank of its first match), the object
// top-1 and its pose error (engine::step_metrics, as `run` reports them). Prints one row per run and
// step with --rows, one row per region with --regions, then the curves over all runs:
//   part rate  = regions (>= 50 % of their points on the true object) with the true part in the
//                filter's top 5, over those regions
//   object rate = runs whose top-1 object hypothesis is the true object
//   pose error = mean ADD (mm) of the top-1 over the runs where it is the true object; adds_mm: the
//                same with the symmetry-aware ADD-S (a cube's or a cylinder's pose is ambiguous)
//
//   bench_parts_curves --db DB [--seed S] [--rows] [--regions] [--set name=value]... SESSION...

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "core/engine/engine.hpp"
#include "core/engine/metrics.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/mapping/step_contacts.hpp"
#include "core/parts/parts_recognizer.hpp"
#include "core/parts/recording_params.hpp"
#include "core/parts/region_truth.hpp"
#include "core/parts/sensel_free_space.hpp"
#include "core/recognition/evaluation.hpp"
#include "core/sensor/edge_periphery.hpp"
#include "core/sensor/tactile_edges.hpp"
#include "core/session/session_store.hpp"

using namespace haptoscope;

namespace {

struct StepCurve {
  int runs = 0, correct = 0, regions = 0, part_top5 = 0, part_top1 = 0, with_part_run = 0;
  double pose_sum = 0.0, adds_sum = 0.0, part_pose_sum = 0.0;
  int part_pose_n = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string db_path;
  std::uint64_t seed = 0;
  bool has_seed = false, rows = false, region_rows = false, sensel_free = false, free_only = false;
  parts::SenselFreeParams sensel_params;
  std::vector<std::string> sessions, sets;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--db" && i + 1 < argc) {
      db_path = argv[++i];
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::stoull(argv[++i]);
      has_seed = true;
    } else if (a == "--set" && i + 1 < argc) {
      sets.emplace_back(argv[++i]);
    } else if (a == "--rows") {
      rows = true;
    } else if (a == "--regions") {
      region_rows = true;
    } else if (a == "--free-only") {
      free_only = sensel_free = true;
    } else if (a == "--sensel" && i + 1 < argc) {
      std::sscanf(argv[++i], "%lf,%lf,%lf,%lf", &sensel_params.spacing, &sensel_params.leaf,
                  &sensel_params.contact_clearance, &sensel_params.own_clearance);
    } else if (a == "--sensel-free") {
      sensel_free = true;
    } else {
      sessions.push_back(a);
    }
  }
  if (db_path.empty() || sessions.empty()) {
    std::fprintf(stderr,
                 "usage: bench_parts_curves --db DB [--seed S] [--rows] [--regions] [--set name=value]... "
                 "SESSION...\n");
    return 2;
  }
  auto db = database::load_database(db_path);
  if (!db) return std::fprintf(stderr, "%s\n", db.error().message.c_str()), 1;
  auto part_db = parts::load_part_database(*db, db_path);
  if (!part_db) return std::fprintf(stderr, "%s\n", part_db.error().message.c_str()), 1;
  parts::PartsParams params;
  for (const std::string& s : sets)
    if (Status st = parts::set_parts_param(params, s); !st)
      return std::fprintf(stderr, "--set %s: %s\n", s.c_str(), st.error().message.c_str()), 2;
  std::printf("database %s: %zu objects, %zu parts; filter N=%d R=%d W=%d np=%d\n", db_path.c_str(),
              db->objects.size(), part_db->size(), params.filter.num_triplets,
              params.filter.registrations_per_triplet, params.filter.pruning_neighbours,
              params.filter.num_hypotheses);
  if (rows)
    std::printf("run  object  step  regions  on_object  true_part_top5  top1_object  correct  pose_mm\n");
  if (region_rows)
    std::printf(
        "run  step  region  status  points  on_obj  true_part  share  rank  part_add_mm  top1_part  "
        "lw_top1  lw_true_pose\n");

  std::map<int, StepCurve> curves;
  for (std::size_t run = 0; run < sessions.size(); ++run) {
    auto session = session::read_session(sessions[run]);
    if (!session) return std::fprintf(stderr, "%s\n", session.error().message.c_str()), 1;
    if (!session->has_ground_truth || session->ground_truth.T_world_object.empty())
      return std::fprintf(stderr, "%s: no ground truth\n", sessions[run].c_str()), 1;
    const auto truth_index = db->find(session->ground_truth.object);
    const int true_object = truth_index ? static_cast<int>(*truth_index) : -1;
    const geometry::Cloud no_points;
    const geometry::Cloud& true_points =
        true_object >= 0 ? db->objects[static_cast<std::size_t>(true_object)].model.fine_points : no_points;
    // As parts::run_parts_session, keeping the cumulative edges for the regions' ground truth.
    const recognition::RecognitionParams& rp = params.filter;
    mapping::SessionMapper mapper(session->sensors, engine::mapping_params_for(rp));
    mapping::CumulativeEdges edges;
    sensor::EdgeDetectionParams detection;
    detection.contact_threshold = rp.contact_threshold;
    sensor::SensorModelParams model;
    model.contact_threshold = detection.contact_threshold;
    parts::PartsRecognizer recognizer(*part_db, params, has_seed ? seed : session->metadata.seed);
    parts::SenselFreeSpace sensel_space(sensel_params);
    for (const session::Step& step : session->steps) {
      const mapping::StepMaps maps = mapper.add(step);
      sensel_space.add(step.free_space,
                       mapping::step_contact_points(step, session->sensors, engine::mapping_params_for(rp)));
      const geometry::Cloud sensel_cloud =
          sensel_free ? sensel_space.cloud(maps.cumulative_cloud) : geometry::Cloud{};
      const geometry::Cloud& part_free = sensel_free ? sensel_cloud : maps.free_space_cloud;
      if (step.valid)
        for (const sensor::TactileImage& image : step.images) {
          const session::SensorLayout* layout = nullptr;
          for (const auto& l : session->sensors)
            if (l.id == image.sensor_id) layout = &l;
          if (layout == nullptr || !layout->used_for_contact) continue;
          edges.add(sensor::edges_to_world(
                        sensor::detect_edges_without_peripheries(
                            image, *layout, detection,
                            parts::with_recording_params(params, session->metadata).regions.edge_max_rise),
                        image, *layout, model),
                    step.index);
        }
      if (free_only) {
        const auto k =
            std::min(static_cast<std::size_t>(step.index), session->ground_truth.T_world_object.size() - 1);
        const auto& obj = db->objects[static_cast<std::size_t>(true_object)].model;
        const recognition::Evaluation ev =
            recognition::evaluate(session->ground_truth.T_world_object[k], maps.cumulative_cloud, part_free,
                                  obj.distance_field, recognition::evaluation_params(rp));
        int within = 0;
        const geometry::Pose T_ow = session->ground_truth.T_world_object[k].inverse(Eigen::Isometry);
        for (const auto& q : part_free)
          if (obj.distance_field.distance(T_ow * q) <= rp.d_thresh) ++within;
        std::printf(
            "free %3zu %-18s %3d  samples %6zu  within_dthresh %5d  free_err %8.2f  contact_err %.4f\n", run,
            session->ground_truth.object.c_str(), step.index, part_free.size(), within, ev.free_error_sum,
            ev.mean_contact_error);
        continue;
      }
      parts::PartsStepInput in;
      in.step = step.index;
      in.edges = &edges;
      in.cumulative_cloud = &maps.cumulative_cloud;
      in.free_cloud = rp.use_free_space ? &part_free : nullptr;
      in.cumulative_normals = &maps.cumulative_normals;
      const parts::PartsStepOutput out = recognizer.step(in, nullptr);
      const auto k =
          std::min(static_cast<std::size_t>(step.index), session->ground_truth.T_world_object.size() - 1);
      const geometry::Pose& T_true = session->ground_truth.T_world_object[k];

      std::vector<recognition::TrackedHypothesis> ranked;
      for (const auto& h : out.objects) {
        recognition::TrackedHypothesis t;
        t.hypothesis.object = h.object;
        t.hypothesis.T_world_object = h.T_world_object;
        t.hypothesis.evaluation.weight = h.weight;
        ranked.push_back(std::move(t));
      }
      const engine::GroundTruthMetrics m = engine::step_metrics(ranked, true_object, true_points, T_true);
      StepCurve& c = curves[step.index];
      ++c.runs;
      c.correct += m.correct ? 1 : 0;
      if (m.correct) {
        c.pose_sum += m.pose_error_m;
        c.adds_sum += m.symmetric_pose_error_m;
      }
      int on_object = 0, top5 = 0;
      for (const parts::RegionReport& r : out.regions) {
        if (r.status == parts::RegionStatus::deleted) continue;
        const mapping::CumulativeEdge* edge = nullptr;
        for (const auto& e : edges.edges())
          if (e.id == r.id) edge = &e;
        if (edge == nullptr) continue;
        const geometry::Cloud cloud =
            parts::segment_region(edge->points, maps.cumulative_cloud, params.regions.region_distance);
        const parts::RegionTruth t = parts::region_truth(cloud, r.matches, *part_db, true_object, T_true);
        // Eq 5.1 of the true part at the true pose on this region (what the filter should find).
        double lw_true = 0.0;
        if (t.part >= 0) {
          const geometry::Pose T_true_part =
              T_true * part_db->info[static_cast<std::size_t>(t.part)].T_object_part;
          const geometry::Cloud no_free;
          const geometry::Cloud& free = rp.use_free_space ? part_free : no_free;
          lw_true = recognition::evaluate(
                        T_true_part, cloud, free,
                        part_db->parts.objects[static_cast<std::size_t>(t.part)].model.distance_field,
                        recognition::evaluation_params(rp))
                        .log_weight;
        }
        if (region_rows)
          std::printf("%3zu  %4d  %6d  %-9s %6d  %6.2f  %-18s %5.2f  %4d  %11.1f  %-18s %9.4f %9.4f\n", run,
                      step.index, r.id, parts::to_string(r.status), r.points, t.object_share,
                      t.part >= 0 ? part_db->info[static_cast<std::size_t>(t.part)].name.c_str() : "-",
                      t.share, t.rank >= 0 ? t.rank + 1 : -1, 1000.0 * t.pose_error_m,
                      r.matches.empty()
                          ? "-"
                          : part_db->info[static_cast<std::size_t>(r.matches.front().part)].name.c_str(),
                      r.matches.empty() ? 0.0 : r.matches.front().log_weight, lw_true);
        if (t.object_share < 0.5) continue;
        ++on_object;
        ++c.regions;
        if (t.rank >= 0 && t.rank < 5) {
          ++top5;
          ++c.part_top5;
          c.part_pose_sum += t.pose_error_m;
          ++c.part_pose_n;
        }
        if (t.rank == 0) ++c.part_top1;
      }
      if (top5 > 0) ++c.with_part_run;
      if (rows)
        std::printf("%3zu  %-18s %4d  %7zu  %9d  %14d  %-18s %7d  %7.1f\n", run,
                    session->ground_truth.object.c_str(), step.index, out.regions.size(), on_object, top5,
                    out.objects.empty()
                        ? "-"
                        : db->objects[static_cast<std::size_t>(out.objects.front().object)].info.name.c_str(),
                    m.correct ? 1 : 0, 1000.0 * m.pose_error_m);
    }
    std::fflush(stdout);
  }
  std::printf("\n%4s %5s %8s %9s %9s %10s %9s %10s %10s %10s\n", "step", "runs", "regions", "part_top5",
              "part_top1", "run_part5", "object", "pose_mm", "adds_mm", "part_add");
  for (const auto& [step, c] : curves) {
    const auto pct = [](int a, int b) { return b > 0 ? 100.0 * a / b : 0.0; };
    std::printf("%4d %5d %8d %8.0f%% %8.0f%% %9.0f%% %8.0f%% %10.1f %10.1f %10.1f\n", step, c.runs, c.regions,
                pct(c.part_top5, c.regions), pct(c.part_top1, c.regions), pct(c.with_part_run, c.runs),
                pct(c.correct, c.runs), c.correct > 0 ? 1000.0 * c.pose_sum / c.correct : 0.0,
                c.correct > 0 ? 1000.0 * c.adds_sum / c.correct : 0.0,
                c.part_pose_n > 0 ? 1000.0 * c.part_pose_sum / c.part_pose_n : 0.0);
  }
  return 0;
}
