// Query normals and feature correspondences on recorded sessions (docs/accuracy.md, "Why the targets
// are missed", cause 2). For every session (with ground truth, its object in the database) at one
// step, for each way of computing the query normals:
//   pca-centroid  PCA on PC_cum at normal_radius, flipped away from the cloud centroid (before r3);
//   pad           the normal of the pads that touched the point, averaged per voxel (r3,
//                 mapping::step_contact_samples);
//   pca-oriented, pca15-oriented  PCA at normal_radius / 1.5 x, oriented by the pad normals;
//   true          the normal of the nearest database fine point at the true pose (the reference);
// it prints the median angle to the true normal, the share facing the same side, and how many
// cumulative points have a correct correspondence among the W nearest database features (the true
// object's coarse point within 1 cm of the true position): the Batch RANSAC pruning can only find
// the pose from those. Figures only; nothing is timed or asserted.
//
//   bench_query_normals --db DB [--step K] [--w W] SESSION...

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "bench/truth_sessions.hpp"
#include "core/database/database.hpp"
#include "core/features/fpfh.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/recognition/batch_ransac.hpp"
#include "core/recognition/mapping_params_for.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/session/session_store.hpp"

using namespace haptoscope;

namespace {

constexpr const char* kTool = "bench_query_normals";

struct Figures {
  double median_deg = 0.0;
  double same_side = 0.0;
  int correct = 0;
  int points = 0;
  int interior_correct = 0;
  int interior = 0;
};

Figures measure(const geometry::Cloud& cloud, const std::vector<Eigen::Vector3d>& normals,
                const std::vector<Eigen::Vector3d>& truth, const std::vector<std::uint8_t>& border,
                const database::Database& db, int object, const geometry::Pose& T_object_world,
                const recognition::RecognitionParams& params, int w) {
  Figures f;
  std::vector<double> angles;
  int same = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (normals[i].squaredNorm() == 0.0 || truth[i].squaredNorm() == 0.0) continue;
    const double c = std::clamp(normals[i].dot(truth[i]), -1.0, 1.0);
    same += c > 0 ? 1 : 0;
    angles.push_back(std::acos(std::abs(c)) * 180.0 / M_PI);
  }
  if (!angles.empty()) {
    std::nth_element(angles.begin(), angles.begin() + angles.size() / 2, angles.end());
    f.median_deg = angles[angles.size() / 2];
    f.same_side = static_cast<double>(same) / static_cast<double>(angles.size());
  }
  const std::vector<features::Fpfh> feats = features::compute_fpfh(cloud, normals, params.feature_radius);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (bench::all_zero(feats[i])) continue;
    const bool ok = bench::correct_among_nearest(db, feats[i], object, T_object_world * cloud[i], w);
    ++f.points;
    f.correct += ok ? 1 : 0;
    if (border[i] == 0) {
      ++f.interior;
      f.interior_correct += ok ? 1 : 0;
    }
  }
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  // --sigma: the Eq 3.2 resampling of the sensel heights (default: params')
  const bench::BenchArgs args = bench::parse_bench_args(
      argc, argv, kTool, "bench_query_normals --db DB [--step K] [--w W] [--sigma S] SESSION...",
      {{"step", -1}, {"w", 3000}, {"sigma", -1}});
  const int step = args.integer("step"), w = args.integer("w");
  const double sigma = args.options.at("sigma");
  const std::vector<std::string>& sessions = args.sessions;
  auto db = database::load_database(args.db);
  if (!db) bench::die(kTool, db.error().message);
  const recognition::RecognitionParams params;
  mapping::MappingParams mp = recognition::mapping_params_for(params);
  if (sigma >= 0.0) mp.sigma_sensel = sigma;
  std::printf("%-34s %5s %5s | %-28s | %-28s | %-20s\n", "session", "pts", "inter",
              "pca-centroid: deg same corr", "pad: deg same corr (int)", "true: corr (int)");
  Figures sum[3];
  std::map<std::string, int> variant_sum;
  for (const std::string& path : sessions) {
    const bench::TruthSession ts = bench::load_truth_session(path, *db, kTool);
    const session::Session* s = &ts.session;
    const int obj = ts.object;
    const int last = ts.last_step(step);
    const std::vector<mapping::StepMaps> maps = mapping::map_session(*s, mp, last);
    const mapping::StepMaps& m = maps.back();
    const geometry::Cloud& cloud = m.cumulative_cloud;
    if (cloud.size() < 3) continue;
    const geometry::Pose T_world_object = s->ground_truth.T_world_object[static_cast<std::size_t>(last)];
    const geometry::Pose T_object_world = ts.T_object_world(last);
    const database::DatabaseObject& o = db->objects[static_cast<std::size_t>(obj)];
    std::vector<Eigen::Vector3d> truth(cloud.size(), Eigen::Vector3d::Zero());
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      const geometry::Neighbour n = o.fine_tree.nearest(T_object_world * cloud[i]);
      if (n.index >= 0)
        truth[i] = T_world_object.linear() * o.model.fine_normals[static_cast<std::size_t>(n.index)];
    }
    const std::vector<Eigen::Vector3d> pca = recognition::input_normals(cloud, params);
    {
      // Variants: PCA on PC_cum (normal_radius and 1.5 x) oriented by the pad normals.
      const auto orient = [&](std::vector<Eigen::Vector3d> n) {
        for (std::size_t i = 0; i < n.size(); ++i)
          if (n[i].dot(m.cumulative_normals[i]) < 0) n[i] = -n[i];
        return n;
      };
      recognition::RecognitionParams wide = params;
      wide.normal_radius = 1.5 * params.normal_radius;
      const std::vector<std::pair<const char*, std::vector<Eigen::Vector3d>>> variants = {
          {"pca-oriented", orient(pca)}, {"pca15-oriented", orient(recognition::input_normals(cloud, wide))}};
      for (const auto& [name, normals] : variants) {
        const Figures v =
            measure(cloud, normals, truth, m.cumulative_boundary, *db, obj, T_object_world, params, w);
        std::printf("    %-15s %5.1f deg %4.0f%% same side, %4d correct\n", name, v.median_deg,
                    100 * v.same_side, v.correct);
        variant_sum[name] += v.correct;
      }
    }
    const Figures a = measure(cloud, pca, truth, m.cumulative_boundary, *db, obj, T_object_world, params, w);
    const Figures b = measure(cloud, m.cumulative_normals, truth, m.cumulative_boundary, *db, obj,
                              T_object_world, params, w);
    const Figures c =
        measure(cloud, truth, truth, m.cumulative_boundary, *db, obj, T_object_world, params, w);
    int interior = 0;
    for (std::uint8_t v : m.cumulative_boundary) interior += v == 0 ? 1 : 0;
    std::printf(
        "%-34s %5zu %5d | %5.1f %4.0f%% %4d/%-4d      | %5.1f %4.0f%% %4d (%3d/%3d) | %4d (%3d/%3d)\n",
        s->ground_truth.object.c_str(), cloud.size(), interior, a.median_deg, 100 * a.same_side, a.correct,
        a.points, b.median_deg, 100 * b.same_side, b.correct, b.interior_correct, b.interior, c.correct,
        c.interior_correct, c.interior);
    for (int k = 0; k < 3; ++k) {
      const Figures& f = k == 0 ? a : k == 1 ? b : c;
      sum[k].correct += f.correct;
      sum[k].points += f.points;
      sum[k].interior += f.interior;
      sum[k].interior_correct += f.interior_correct;
    }
  }
  const char* names[3] = {"pca-centroid", "pad", "true"};
  for (int k = 0; k < 3; ++k)
    std::printf(
        "total %-13s correct correspondences %d of %d points (%.1f %%); interior %d of %d (%.1f %%)\n",
        names[k], sum[k].correct, sum[k].points, 100.0 * sum[k].correct / std::max(1, sum[k].points),
        sum[k].interior_correct, sum[k].interior,
        100.0 * sum[k].interior_correct / std::max(1, sum[k].interior));
  for (const auto& [name, n] : variant_sum)
    std::printf("total %-15s correct correspondences %d\n", name.c_str(), n);
  return 0;
}
