// Why the region filters miss the true part (issue 6, docs/parts.md "Diagnosis"): for each recorded
// session with ground truth, at the chosen steps, per region on the true object (parts::region_truth):
//   points       the region's input points
//   state_rank   rank of the true part in the filter's state (what the part rate counts; 0 = none)
//   regs / true  registrations of one fresh search on the region (the filters' search: part_ransac, or
//                Batch RANSAC with part_feature_pruning=1; all of them, keep = 0) /
//                those naming the true part
//   near         of those, the ones within 5 mm ADD-S of the true part's true pose
//   best_rank    rank of the first registration naming the true part among all registrations
//   feat_in_W    share of the region's points (on the true part) whose true correspondence (the true
//                part's nearest sparse point at the true pose) is among the W nearest part features
//   feat_rank    median rank of that correspondence among all part features (1 = nearest)
//   lw_true      Eq 5.1 log weight of the true part at the true pose; lw_top: the state's top-1
// then one summary row per step over all regions.
//
//   bench_parts_diagnose --db DB [--steps 4,8,12] [--set name=value]... SESSION...

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/engine/engine.hpp"
#include "core/features/fpfh.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/parts/part_ransac.hpp"
#include "core/parts/parts_recognizer.hpp"
#include "core/parts/recording_params.hpp"
#include "core/parts/region_truth.hpp"
#include "core/recognition/batch_ransac.hpp"
#include "core/recognition/evaluation.hpp"
#include "core/recognition/hypothesis_ops.hpp"
#include "core/sensor/edge_periphery.hpp"
#include "core/sensor/tactile_edges.hpp"
#include "core/session/session_store.hpp"

using namespace haptoscope;

namespace {

struct Summary {
  int regions = 0, in_state_top5 = 0, registered = 0, registered_near = 0, registered_top5 = 0;
  double feat_in_w = 0.0, points = 0.0;
};

std::vector<int> parse_steps(const std::string& s) {
  std::vector<int> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(std::stoi(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string db_path;
  std::vector<int> steps{4, 8, 12};
  std::vector<std::string> sessions, sets;
  // Region features: "region" (FPFH of the region cloud with the pads' normals, what the filters use),
  // "flip" (the same with the normals negated), "tactile" (the Eq 9.1 Tactile-Image features),
  // "truecloud" (each region point replaced by its nearest true-object point at the true pose, with
  // its database normal: the region's support without noise or misregistration).
  std::string variant = "region";
  bool point_rows = false;  // --points: one line per region on where its points lie against the truth
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--db" && i + 1 < argc)
      db_path = argv[++i];
    else if (a == "--steps" && i + 1 < argc)
      steps = parse_steps(argv[++i]);
    else if (a == "--variant" && i + 1 < argc)
      variant = argv[++i];
    else if (a == "--set" && i + 1 < argc)
      sets.emplace_back(argv[++i]);
    else if (a == "--points")
      point_rows = true;
    else
      sessions.push_back(a);
  }
  if (db_path.empty() || sessions.empty()) {
    std::fprintf(stderr,
                 "usage: bench_parts_diagnose --db DB [--steps 4,8,12] [--set name=value]... SESSION...\n");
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
  const recognition::RecognitionParams& rp = params.filter;
  const database::Database& pdb = part_db->parts;
  std::printf("variant %s; ", variant.c_str());
  std::printf("database %s: %zu parts, %zu part features; filter N=%d R=%d W=%d np=%d d_outlier=%.3f\n",
              db_path.c_str(), part_db->size(), pdb.feature_index.size(), rp.num_triplets,
              rp.registrations_per_triplet, rp.pruning_neighbours, rp.num_hypotheses, rp.d_outlier);
  std::printf("%-18s %4s %4s %-18s %6s %5s %6s %5s %5s %5s %9s %9s %9s %9s  %s\n", "object", "step", "reg",
              "true_part", "points", "share", "state", "regs", "true", "near", "best_rank", "feat_in_W",
              "feat_rank", "lw_true", "lw_top / top1");

  // Global index of each part feature: (part, sparse point) -> position in construction order.
  std::map<std::pair<int, int>, std::size_t> feature_pos;
  for (std::size_t i = 0; i < pdb.feature_index.size(); ++i)
    feature_pos[{pdb.feature_index.ref(i).object, pdb.feature_index.ref(i).point}] = i;
  std::vector<features::Fpfh> all_features(pdb.feature_index.size());
  for (std::size_t i = 0; i < pdb.feature_index.size(); ++i) {
    const auto& r = pdb.feature_index.ref(i);
    all_features[i] =
        pdb.objects[static_cast<std::size_t>(r.object)].model.features[static_cast<std::size_t>(r.point)];
  }

  std::map<int, Summary> summary;
  for (const std::string& path : sessions) {
    auto session = session::read_session(path);
    if (!session) return std::fprintf(stderr, "%s\n", session.error().message.c_str()), 1;
    if (!session->has_ground_truth || session->ground_truth.T_world_object.empty())
      return std::fprintf(stderr, "%s: no ground truth\n", path.c_str()), 1;
    const auto truth_index = db->find(session->ground_truth.object);
    const int true_object = truth_index ? static_cast<int>(*truth_index) : -1;
    mapping::SessionMapper mapper(session->sensors, engine::mapping_params_for(rp));
    mapping::CumulativeEdges edges;
    sensor::EdgeDetectionParams detection;
    detection.contact_threshold = rp.contact_threshold;
    sensor::SensorModelParams model;
    model.contact_threshold = detection.contact_threshold;
    parts::PartsRecognizer recognizer(*part_db, params, session->metadata.seed);
    for (const session::Step& step : session->steps) {
      const mapping::StepMaps maps = mapper.add(step);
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
      parts::PartsStepInput in;
      in.step = step.index;
      in.edges = &edges;
      in.cumulative_cloud = &maps.cumulative_cloud;
      in.free_cloud = rp.use_free_space ? &maps.free_space_cloud : nullptr;
      in.cumulative_normals = &maps.cumulative_normals;
      const parts::PartsStepOutput out = recognizer.step(in, nullptr);
      if (std::find(steps.begin(), steps.end(), step.index) == steps.end()) continue;
      const auto k =
          std::min(static_cast<std::size_t>(step.index), session->ground_truth.T_world_object.size() - 1);
      const geometry::Pose& T_true = session->ground_truth.T_world_object[k];
      const geometry::Cloud no_free;
      const geometry::Cloud& free = rp.use_free_space ? maps.free_space_cloud : no_free;
      for (const parts::RegionReport& r : out.regions) {
        if (r.status == parts::RegionStatus::deleted) continue;
        const mapping::CumulativeEdge* edge = nullptr;
        for (const auto& e : edges.edges())
          if (e.id == r.id) edge = &e;
        if (edge == nullptr) continue;
        const std::vector<int> idx = parts::segment_region_indices(edge->points, maps.cumulative_cloud,
                                                                   params.regions.region_distance);
        geometry::Cloud cloud;
        std::vector<Eigen::Vector3d> normals;
        for (int i : idx) {
          cloud.push_back(maps.cumulative_cloud[static_cast<std::size_t>(i)]);
          normals.push_back(maps.cumulative_normals[static_cast<std::size_t>(i)]);
        }
        const parts::RegionTruth t = parts::region_truth(cloud, r.matches, *part_db, true_object, T_true);
        if (t.part < 0 || t.object_share < 0.5) continue;
        const geometry::Pose T_true_part =
            T_true * part_db->info[static_cast<std::size_t>(t.part)].T_object_part;
        const auto& true_model = pdb.objects[static_cast<std::size_t>(t.part)];

        // One fresh search as the filters run it (part_ransac or Batch RANSAC), every registration kept.
        std::vector<recognition::Hypothesis> regs;
        const std::uint64_t fresh_seed = 1234567u + static_cast<std::uint64_t>(step.index);
        if (params.search.feature_pruning) {
          recognition::BatchRansacInput ri{cloud, free};
          ri.normals = &normals;
          ri.ops = &recognition::field_ops();
          ri.keep = 0;
          regs = recognition::batch_ransac(ri, pdb, rp, fresh_seed, nullptr, nullptr, 2);
        } else {
          regs = parts::part_ransac({cloud, normals, free, 0}, pdb, rp, params.search, fresh_seed);
        }
        int n_true = 0, n_near = 0, best_rank = -1;
        for (std::size_t i = 0; i < regs.size(); ++i) {
          if (regs[i].object != t.part) continue;
          ++n_true;
          if (best_rank < 0) best_rank = static_cast<int>(i);
          if (parts::part_pose_error(*part_db, t.part, regs[i].T_world_object, T_true_part) < 0.005) ++n_near;
        }

        // Feature ranks of the true correspondences.
        std::vector<features::Fpfh> f;
        if (variant == "tactile" && maps.cumulative_features.size() == maps.cumulative_cloud.size()) {
          for (int i : idx) f.push_back(maps.cumulative_features[static_cast<std::size_t>(i)]);
        } else if (variant == "truecloud") {
          const auto& obj = db->objects[static_cast<std::size_t>(true_object)];
          const geometry::Pose T_object_world = T_true.inverse(Eigen::Isometry);
          geometry::Cloud ideal;
          std::vector<Eigen::Vector3d> ideal_normals;
          for (const auto& p : cloud) {
            const auto nn = obj.fine_tree.nearest(T_object_world * p);
            ideal.push_back(T_true * obj.model.fine_points[static_cast<std::size_t>(nn.index)]);
            ideal_normals.push_back(T_true.linear() *
                                    obj.model.fine_normals[static_cast<std::size_t>(nn.index)]);
          }
          f = features::compute_fpfh(ideal, ideal_normals, rp.feature_radius);
        } else {
          std::vector<Eigen::Vector3d> n = normals;
          if (variant == "flip")
            for (auto& v : n) v = -v;
          f = features::compute_fpfh(cloud, n, rp.feature_radius);
        }
        const geometry::KdTree sparse_tree(true_model.model.coarse_points);
        const geometry::Pose T_part_world = T_true_part.inverse(Eigen::Isometry);
        std::vector<double> ranks;
        int in_w = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
          const auto nn = sparse_tree.nearest(T_part_world * cloud[i]);
          if (nn.distance > 0.005) continue;  // not on the true part
          const auto pos = feature_pos.find({t.part, static_cast<int>(nn.index)});
          if (pos == feature_pos.end()) continue;
          const features::Fpfh& truth_f = all_features[pos->second];
          const auto dist = [&](const features::Fpfh& a) {
            double s = 0.0;
            for (std::size_t b = 0; b < a.size(); ++b) s += (a[b] - f[i][b]) * (a[b] - f[i][b]);
            return s;
          };
          const double d_true = dist(truth_f);
          std::size_t closer = 0;
          for (const features::Fpfh& g : all_features)
            if (dist(g) < d_true) ++closer;
          ranks.push_back(static_cast<double>(closer + 1));
          if (static_cast<int>(closer) < rp.pruning_neighbours) ++in_w;
        }
        std::sort(ranks.begin(), ranks.end());
        const double median_rank = ranks.empty() ? 0.0 : ranks[ranks.size() / 2];
        const double share_in_w = ranks.empty() ? 0.0 : static_cast<double>(in_w) / ranks.size();

        const recognition::Evaluation ev_true = recognition::evaluate(
            T_true_part, cloud, free, true_model.model.distance_field, recognition::evaluation_params(rp));
        const double lw_true = ev_true.log_weight;
        if (point_rows) {
          // Where the region's points lie against the truth: on the true object's surface (fine cloud
          // within 3 mm at the true pose), within 5 / 10 mm of any part of the true object, and its edge
          // points within 5 mm of any of the true object's part edges; lw_true split into Eq 4.1's mean
          // and the free-space term.
          const auto& obj = db->objects[static_cast<std::size_t>(true_object)];
          const geometry::Pose T_object_world = T_true.inverse(Eigen::Isometry);
          int on_surface = 0, near_part5 = 0, near_part10 = 0, off_part_on_surface = 0, edge_near = 0;
          for (const auto& p : cloud) {
            const geometry::Vec3 q = T_object_world * p;
            const bool on = obj.fine_tree.nearest(q).distance < 0.003;
            double best = 1e9;
            for (int part : part_db->of_object[static_cast<std::size_t>(true_object)]) {
              const auto& pi = part_db->info[static_cast<std::size_t>(part)];
              const geometry::Vec3 qp = pi.T_object_part.inverse(Eigen::Isometry) * q;
              best = std::min(best,
                              pdb.objects[static_cast<std::size_t>(part)].model.distance_field.distance(qp));
            }
            on_surface += on ? 1 : 0;
            near_part5 += best < 0.005 ? 1 : 0;
            near_part10 += best < 0.010 ? 1 : 0;
            off_part_on_surface += (on && best >= 0.010) ? 1 : 0;
          }
          geometry::Cloud true_edges;
          for (int part : part_db->of_object[static_cast<std::size_t>(true_object)]) {
            const auto& pi = part_db->info[static_cast<std::size_t>(part)];
            for (const auto& e : pi.edge_points) true_edges.push_back(pi.T_object_part * e);
          }
          const geometry::KdTree edge_tree(true_edges);
          for (const auto& e : edge->points)
            edge_near +=
                (!true_edges.empty() && edge_tree.nearest(T_object_world * e).distance < 0.005) ? 1 : 0;
          const double n = std::max<std::size_t>(1, cloud.size());
          std::printf(
              "  points %zu: on_surface %.2f  near_part<5mm %.2f  <10mm %.2f  on_surface_but_>10mm %.2f;  "
              "edge points %zu near a true edge %.2f;  lw_true contact %.4f free %.4f (%d free pts)\n",
              cloud.size(), on_surface / n, near_part5 / n, near_part10 / n, off_part_on_surface / n,
              edge->points.size(),
              edge->points.empty() ? 0.0 : static_cast<double>(edge_near) / edge->points.size(),
              -ev_true.mean_contact_error, ev_true.log_weight + ev_true.mean_contact_error,
              ev_true.free_points);
        }
        std::printf("%-18s %4d %4d %-18s %6zu %5.2f %6d %5zu %5d %5d %9d %9.2f %9.0f %9.4f  %.4f %s\n",
                    session->ground_truth.object.c_str(), step.index, r.id,
                    part_db->info[static_cast<std::size_t>(t.part)].name.c_str(), cloud.size(), t.share,
                    t.rank + 1, regs.size(), n_true, n_near, best_rank + 1, share_in_w, median_rank, lw_true,
                    r.matches.empty() ? 0.0 : r.matches.front().log_weight,
                    r.matches.empty()
                        ? "-"
                        : part_db->info[static_cast<std::size_t>(r.matches.front().part)].name.c_str());
        Summary& s = summary[step.index];
        ++s.regions;
        s.points += static_cast<double>(cloud.size());
        s.in_state_top5 += (t.rank >= 0 && t.rank < 5) ? 1 : 0;
        s.registered += n_true > 0 ? 1 : 0;
        s.registered_near += n_near > 0 ? 1 : 0;
        s.registered_top5 += (best_rank >= 0 && best_rank < 5) ? 1 : 0;
        s.feat_in_w += share_in_w;
      }
    }
    std::fflush(stdout);
  }
  std::printf("\n%4s %7s %11s %12s %15s %16s %15s %10s\n", "step", "regions", "mean_points", "state_top5",
              "true_registered", "true_near_pose", "fresh_top5", "feat_in_W");
  for (const auto& [step, s] : summary) {
    const auto pct = [&](double a) { return s.regions > 0 ? 100.0 * a / s.regions : 0.0; };
    std::printf("%4d %7d %11.0f %11.0f%% %14.0f%% %15.0f%% %14.0f%% %9.0f%%\n", step, s.regions,
                s.regions > 0 ? s.points / s.regions : 0.0, pct(s.in_state_top5), pct(s.registered),
                pct(s.registered_near), pct(s.registered_top5), pct(s.feat_in_w));
  }
  return 0;
}
