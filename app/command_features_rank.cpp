// haptoscope features rank: the thesis's §9.1.3 experiment. At steps of recorded sessions, points of
// the cumulative input cloud are sampled; each point's FPFH is looked up among all database features
// and the rank of the database point that truly corresponds to it (ground truth pose, nearest coarse
// point of the true object) is noted. Mean rank with input features from the cumulative cloud PC_cum
// vs from Tactile Images fused by Eq 9.1 (core/features/tactile_feature_cloud.hpp).
// Deviation: the database features here are the scanned model's (core/database), for both kinds;
// the thesis also computed the database features from Tactile Images.

#include <algorithm>
#include <cstdio>
#include <random>

#include "app/cli_args.hpp"
#include "app/features_parts.hpp"
#include "core/database/database.hpp"
#include "core/features/tactile_feature_cloud.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/geometry/voxel_grid.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/sensor/sensor_model.hpp"
#include "core/session/session_store.hpp"

namespace haptoscope::app {

namespace {

const std::vector<FlagSpec> kRankFlags = {
    {"db", true, "DB: the object database (required)"},
    {"session", true, "FILE: a recorded session with ground truth (repeat the flag for several)"},
    {"steps", true, "N: use steps 1..N of each session (default 20, §9.1.3)"},
    {"samples", true, "K: sampled points per session (default 1000, §9.1.3)"},
    {"seed", true, "S: sampling seed (default 1)"},
    {"help", false, "this text"},
};

constexpr const char* kRankSynopsis =
    "haptoscope features rank --db DB --session FILE [--session FILE ...] [--steps N] [--samples K] [--seed "
    "S]";

struct RankTotals {
  double cumulative = 0.0, tactile = 0.0;
  long count = 0;
  long tactile_better = 0;
};

// 1 + the number of database features strictly closer to `query` than the true point's feature.
long rank_of(const database::Database& db, const features::Fpfh& query, std::size_t object,
             std::size_t point) {
  const double d_true = features::feature_distance(query, db.objects[object].model.features[point]);
  long closer = 0;
  for (const database::DatabaseObject& o : db.objects)
    for (const features::Fpfh& f : o.model.features)
      closer += features::feature_distance(query, f) < d_true ? 1 : 0;
  return closer + 1;
}

}  // namespace

int features_rank(const std::vector<std::string>& args) {
  auto a = parse_args(args, kRankFlags, "features rank");
  if (!a) {
    std::fprintf(stderr, "haptoscope: %s\n", a.error().message.c_str());
    return 2;
  }
  if (a->has("help")) {
    std::printf("%s", usage_of(kRankSynopsis, kRankFlags).c_str());
    return 0;
  }
  std::vector<std::string> sessions;
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == "--session") sessions.push_back(args[i + 1]);
  const auto db_path = a->get("db");
  if (!db_path || sessions.empty()) {
    std::fprintf(stderr, "haptoscope: features rank: --db DB and at least one --session FILE are required\n");
    return 2;
  }
  long steps = 20, samples = 1000, seed = 1;
  for (auto [flag, target, lo, hi] :
       {std::tuple{"steps", &steps, 1L, 10000L}, std::tuple{"samples", &samples, 1L, 1000000L},
        std::tuple{"seed", &seed, 0L, 1L << 62}}) {
    if (auto s = a->get(flag)) {
      auto v = parse_integer(*s, flag);
      if (!v || *v < lo || *v > hi) {
        std::fprintf(stderr, "haptoscope: --%s: expected %ld..%ld, got %s\n", flag, lo, hi, s->c_str());
        return 2;
      }
      *target = *v;
    }
  }
  auto db = database::load_database(*db_path);
  if (!db) {
    std::fprintf(stderr, "haptoscope: %s\n", db.error().message.c_str());
    return 1;
  }
  const recognition::RecognitionParams rp;  // voxel_leaf, normal and feature radii as recognition uses
  features::FeatureParams fp;
  fp.normal_radius = rp.normal_radius;
  fp.feature_radius = rp.feature_radius;
  fp.threads = 0;
  sensor::SensorModelParams model;
  model.contact_threshold = rp.contact_threshold;
  std::printf("database %s: %zu objects; voxel leaf %.3g m, normal radius %.3g m, feature radius %.3g m\n",
              db_path->c_str(), db->objects.size(), rp.voxel_leaf, fp.normal_radius, fp.feature_radius);
  std::printf("%-22s %8s %14s %14s %10s\n", "session (object)", "samples", "rank PC_cum", "rank Tactile",
              "TI better");
  RankTotals all;
  for (const std::string& path : sessions) {
    auto s = session::read_session(path);
    if (!s) {
      std::fprintf(stderr, "haptoscope: %s\n", s.error().message.c_str());
      return 1;
    }
    if (!s->has_ground_truth) {
      std::fprintf(stderr, "haptoscope: %s: no ground truth (the true pose is needed for the true point)\n",
                   path.c_str());
      return 1;
    }
    const auto object = db->find(s->ground_truth.object);
    if (!object) {
      std::fprintf(stderr, "haptoscope: %s: object \"%s\" is not in the database %s\n", path.c_str(),
                   s->ground_truth.object.c_str(), db_path->c_str());
      return 1;
    }
    const geometry::KdTree coarse(db->objects[*object].model.coarse_points);
    const int last = static_cast<int>(std::min<long>(steps, static_cast<long>(s->steps.size())));
    const long per_step = std::max(1L, samples / std::max(1, last - 1));
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    geometry::Cloud raw;
    features::TactileFeatureCloud tactile(rp.voxel_leaf);
    RankTotals totals;
    for (int t = 0; t < last; ++t) {
      const session::Step& step = s->steps[static_cast<std::size_t>(t)];
      for (const sensor::TactileImage& image : step.images) {
        const session::SensorLayout* layout = nullptr;
        for (const auto& l : s->sensors)
          if (l.id == image.sensor_id) layout = &l;
        if (layout == nullptr || !layout->used_for_contact) continue;
        geometry::Cloud pts;
        std::vector<bool> border;
        for (const sensor::ContactPoint& c : sensor::contact_points_local(image, *layout, model)) {
          const int r = c.sensel / layout->cols, col = c.sensel % layout->cols;
          pts.push_back(image.T_world_sensor * c.p_sensor);  // Eq 3.3
          border.push_back(r == 0 || col == 0 || r == layout->rows - 1 || col == layout->cols - 1);
        }
        if (pts.empty()) continue;
        raw.insert(raw.end(), pts.begin(), pts.end());
        tactile.add(features::tactile_image_features(pts, border, image.T_world_sensor.translation(), fp));
      }
      if (t == 0 || tactile.size() == 0) continue;  // §9.1.3 samples "during the course of exploration"
      // PC_cum,t and its features (as the recognition pipeline computes them).
      const geometry::Cloud cum = geometry::voxel_grid_filter(raw, rp.voxel_leaf);
      const geometry::KdTree cum_tree(cum);
      std::vector<int> query;
      std::vector<std::size_t> picked;
      std::uniform_int_distribution<std::size_t> pick(0, tactile.size() - 1);
      for (long k = 0; k < per_step; ++k) {
        const std::size_t i = pick(rng);
        picked.push_back(i);
        query.push_back(cum_tree.nearest(tactile.points()[i]).index);
      }
      const auto cum_features = features::compute_fpfh(cum, fp, {}, query);
      const geometry::Pose T_object_world =
          s->ground_truth.T_world_object[static_cast<std::size_t>(t)].inverse();
      for (std::size_t k = 0; k < picked.size(); ++k) {
        const Eigen::Vector3d p = tactile.points()[picked[k]];
        const std::size_t truth = static_cast<std::size_t>(coarse.nearest(T_object_world * p).index);
        const long r_cum = rank_of(*db, cum_features[k], *object, truth);
        const long r_ti = rank_of(*db, tactile.features()[picked[k]], *object, truth);
        totals.cumulative += static_cast<double>(r_cum);
        totals.tactile += static_cast<double>(r_ti);
        totals.tactile_better += r_ti < r_cum ? 1 : 0;
        totals.count += 1;
      }
    }
    if (totals.count == 0) continue;
    std::printf("%-22s %8ld %14.1f %14.1f %9.1f%%\n", s->ground_truth.object.substr(0, 22).c_str(),
                totals.count, totals.cumulative / totals.count, totals.tactile / totals.count,
                100.0 * totals.tactile_better / totals.count);
    all.cumulative += totals.cumulative;
    all.tactile += totals.tactile;
    all.count += totals.count;
    all.tactile_better += totals.tactile_better;
  }
  if (all.count == 0) {
    std::fprintf(stderr,
                 "haptoscope: features rank: no point could be sampled (no contact in the sessions)\n");
    return 1;
  }
  std::size_t db_features = 0;
  for (const auto& o : db->objects) db_features += o.model.features.size();
  const double mc = all.cumulative / all.count, mt = all.tactile / all.count;
  std::printf(
      "all: %ld points, %zu database features: mean rank PC_cum %.1f, Tactile Images %.1f (%.1f %% %s)\n",
      all.count, db_features, mc, mt, 100.0 * std::abs(mc - mt) / mc, mt < mc ? "better" : "worse");
  return 0;
}

}  // namespace haptoscope::app
