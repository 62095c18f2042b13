// Thesis §9.1.3 on recorded sessions: the mean rank of the true database point's feature, with the
// query features the recognition methods use by default (FPFH of the cumulative cloud PC_cum, pad
// normals, feature_radius) and with Tactile-Image features (tactile_image_features: each image's own
// FPFH with the pad normal, border sensels excluded, fused into PC_cum by Eq 9.1). Both on the same
// points: at steps 1..N-1 of every session, PC_cum points that have both features and a true
// correspondence (the true object's coarse point within 1 cm at the ground-truth pose) are sampled
// (seeded); the rank is 1 + the number of database features closer to the query than the true
// point's. Prints per session and overall the mean and median rank both ways, their ratio
// (Tactile Images / PC_cum; < 1: Tactile Images better), the share of points ranked better, and the
// share whose true point is among the W nearest (what Batch RANSAC's pruning keeps), and the mean rank
// of a variant (TI-PCA: PCA normals over each image's own points at normal_radius, oriented by the
// pad normal, instead of the pad normal; MappingParams::tactile_image_normal_radius). Figures only.
//
//   bench_feature_rank --db DB [--steps N] [--samples K] [--seed S] [--w W] SESSION...

#include <algorithm>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "bench/truth_sessions.hpp"
#include "core/engine/engine.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/recognition/recognition_params.hpp"

using namespace haptoscope;

namespace {

constexpr const char* kTool = "bench_feature_rank";

struct Ranks {
  std::vector<long> cumulative, tactile, tactile_pca;
  long tactile_better = 0, cumulative_in_w = 0, tactile_in_w = 0;
  void add(const Ranks& o) {
    cumulative.insert(cumulative.end(), o.cumulative.begin(), o.cumulative.end());
    tactile.insert(tactile.end(), o.tactile.begin(), o.tactile.end());
    tactile_pca.insert(tactile_pca.end(), o.tactile_pca.begin(), o.tactile_pca.end());
    tactile_better += o.tactile_better;
    cumulative_in_w += o.cumulative_in_w;
    tactile_in_w += o.tactile_in_w;
  }
};

double mean(const std::vector<long>& v) {
  double s = 0.0;
  for (long x : v) s += static_cast<double>(x);
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

double median(std::vector<long> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return static_cast<double>(v[v.size() / 2]);
}

void print_row(const std::string& name, const Ranks& r) {
  const double n = static_cast<double>(std::max<std::size_t>(1, r.cumulative.size()));
  const double mc = mean(r.cumulative), mt = mean(r.tactile);
  std::printf("%-22s %7zu %11.1f %11.1f %6.3f %9.0f %9.0f %6.1f%% %6.1f%% %6.1f%% %11.1f\n",
              name.substr(0, 22).c_str(), r.cumulative.size(), mc, mt, mc > 0 ? mt / mc : 0.0,
              median(r.cumulative), median(r.tactile), 100.0 * static_cast<double>(r.tactile_better) / n,
              100.0 * static_cast<double>(r.cumulative_in_w) / n,
              100.0 * static_cast<double>(r.tactile_in_w) / n, mean(r.tactile_pca));
}

}  // namespace

int main(int argc, char** argv) {
  const bench::BenchArgs args = bench::parse_bench_args(
      argc, argv, kTool, "bench_feature_rank --db DB [--steps N] [--samples K] [--seed S] [--w W] SESSION...",
      {{"steps", 20}, {"samples", 1000}, {"seed", 1}, {"w", 3000}});
  const int steps = args.integer("steps"), samples = args.integer("samples"), w = args.integer("w");
  if (steps < 2 || samples < 1 || w < 1)
    bench::die(kTool, "--steps >= 2, --samples >= 1 and --w >= 1 expected");
  auto db = database::load_database(args.db);
  if (!db) bench::die(kTool, db.error().message);
  recognition::RecognitionParams params;  // the recognition defaults (voxel leaf, radii, pad normals)
  params.tactile_image_features = true;   // StepMaps carries both the pad normals and the Eq 9.1 features
  const mapping::MappingParams mp = engine::mapping_params_for(params);
  mapping::MappingParams mp_pca = mp;  // the variant: PCA normals on each image's own points
  mp_pca.tactile_image_normal_radius = params.normal_radius;
  std::size_t db_features = 0;
  for (const auto& o : db->objects) db_features += o.model.features.size();
  std::printf("database %s: %zu objects, %zu features; voxel leaf %.3g m, feature radius %.3g m, W = %d\n",
              args.db.c_str(), db->objects.size(), db_features, params.voxel_leaf, params.feature_radius, w);
  std::printf("%-22s %7s %11s %11s %6s %9s %9s %7s %7s %7s %11s\n", "session (object)", "points",
              "mean PC_cum", "mean TI", "ratio", "med PC_cum", "med TI", "TI bett", "W PCcum", "W TI",
              "mean TI-PCA");
  Ranks all;
  std::mt19937_64 rng(static_cast<std::uint64_t>(args.integer("seed")));
  for (const std::string& path : args.sessions) {
    const bench::TruthSession ts = bench::load_truth_session(path, *db, kTool);
    const int last = ts.last_step(steps - 1);
    if (last < 1) continue;
    const int per_step = std::max(1, samples / last);
    const std::vector<mapping::StepMaps> maps = mapping::map_session(ts.session, mp, last);
    const std::vector<mapping::StepMaps> maps_pca = mapping::map_session(ts.session, mp_pca, last);
    Ranks ranks;
    for (int t = 1; t <= last; ++t) {  // §9.1.3: "during the course of exploration"
      const mapping::StepMaps& m = maps[static_cast<std::size_t>(t)];
      const geometry::Pose T_object_world = ts.T_object_world(t);
      std::vector<int> candidates, truth;
      for (std::size_t i = 0; i < m.cumulative_cloud.size(); ++i) {
        if (bench::all_zero(m.cumulative_features[i]) || m.cumulative_normals[i].squaredNorm() == 0.0)
          continue;
        const int p = bench::true_coarse_point(*db, ts.object, T_object_world * m.cumulative_cloud[i], 0.01);
        if (p < 0) continue;
        candidates.push_back(static_cast<int>(i));
        truth.push_back(p);
      }
      if (candidates.empty()) continue;
      std::vector<std::size_t> pick(candidates.size());
      for (std::size_t k = 0; k < pick.size(); ++k) pick[k] = k;
      std::shuffle(pick.begin(), pick.end(), rng);
      pick.resize(std::min(pick.size(), static_cast<std::size_t>(per_step)));
      std::vector<int> query;
      for (std::size_t k : pick) query.push_back(candidates[k]);
      // PC_cum's features as Batch RANSAC computes them (pad normals, params.tactile_normals).
      const std::vector<features::Fpfh> cum =
          features::compute_fpfh(m.cumulative_cloud, m.cumulative_normals, params.feature_radius, query, 0);
      for (std::size_t q = 0; q < query.size(); ++q) {
        if (bench::all_zero(cum[q])) continue;
        const features::Fpfh& ti = m.cumulative_features[static_cast<std::size_t>(query[q])];
        const int p = truth[pick[q]];
        const long rc = bench::true_point_rank(*db, cum[q], ts.object, p);
        const long rt = bench::true_point_rank(*db, ti, ts.object, p);
        const auto& ti_pca =
            maps_pca[static_cast<std::size_t>(t)].cumulative_features[static_cast<std::size_t>(query[q])];
        ranks.tactile_pca.push_back(
            bench::all_zero(ti_pca) ? rt : bench::true_point_rank(*db, ti_pca, ts.object, p));
        ranks.cumulative.push_back(rc);
        ranks.tactile.push_back(rt);
        ranks.tactile_better += rt < rc ? 1 : 0;
        ranks.cumulative_in_w += rc <= w ? 1 : 0;
        ranks.tactile_in_w += rt <= w ? 1 : 0;
      }
    }
    print_row(ts.name(), ranks);
    all.add(ranks);
  }
  if (all.cumulative.empty())
    bench::die(kTool, "no point could be sampled (no contact with a true correspondence)");
  print_row("all", all);
  const double mc = mean(all.cumulative), mt = mean(all.tactile);
  std::printf(
      "mean rank: PC_cum %.1f, Tactile Images %.1f; ratio TI / PC_cum %.3f (%.1f %% %s; thesis: ~35 %% "
      "better)\n",
      mc, mt, mt / mc, 100.0 * std::abs(mc - mt) / mc, mt < mc ? "better" : "worse");
  const double mv = mean(all.tactile_pca);
  std::printf(
      "variant TI-PCA (PCA normals on each image's own points, oriented by the pad): mean rank %.1f, ratio "
      "%.3f\n",
      mv, mv / mc);
  return 0;
}
