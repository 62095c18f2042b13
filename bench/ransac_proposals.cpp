// Batch RANSAC proposals of the true object on recorded sessions (docs/accuracy.md, session 5). For
// every session (with ground truth, its object in the database) at each of the given steps, and for
// each parameter variant, Batch RANSAC runs on the step's PC_cum and PC_free as BRICPSF gives them
// (pad normals, free space) and every hypothesis is kept; it prints how many registrations are of the
// true object, how many of those lie near the true pose (symmetry-aware ADD-S below 1 cm: within
// ICP's reach), the rank of the best near one and whether BRICPSF would admit it (rank below
// (1-Psi) np = 20 after the variant's max_fresh_per_object limit), and Batch RANSAC's wall time.
// Figures only; nothing is asserted. The variants run on the same inputs and seeds in one run.
//
//   bench_ransac_proposals --db DB [--steps 1,3,5,7] [--variant "name=value,name=value"]... SESSION...
//   (the first variant is always the defaults)
//   bench_ransac_proposals --db DB --points 1 [--steps 3,7] SESSION...
//   instead: per cumulative point, whether the W nearest database features hold a correct
//   correspondence (bench_query_normals' test), by the point's neighbour count within feature_radius
//   (FPFH support) and by patch border / interior: which points make good triplet members.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bench/truth_sessions.hpp"
#include "core/database/database.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/recognition/batch_ransac.hpp"
#include "core/recognition/mapping_params_for.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/session/session_store.hpp"

using namespace haptoscope;

namespace {

constexpr const char* kTool = "bench_ransac_proposals";
constexpr double kNear = 0.01;  // m: ADD-S of a proposal ICP can take to the true pose

struct Variant {
  std::string name;
  recognition::RecognitionParams params;
};

struct Totals {
  int cases = 0, with_true = 0, with_near = 0, admitted = 0, in_state = 0;
  long true_regs = 0, near_regs = 0, hypotheses = 0;
  double seconds = 0.0;
};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

// ADD-S over a strided subsample of the true object's fine points.
double symmetric_error(const database::DatabaseObject& o, const geometry::Pose& T_true,
                       const geometry::Pose& T_est) {
  const geometry::Cloud& pts = o.model.fine_points;
  const std::size_t stride = std::max<std::size_t>(1, pts.size() / 256);
  const geometry::Pose D = T_true.inverse() * T_est;
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < pts.size(); i += stride) {
    const geometry::Neighbour nb = o.fine_tree.nearest(D * pts[i]);
    sum += nb.distance;
    ++n;
  }
  return n > 0 ? sum / n : 1e9;
}

int points_report(const database::Database& db, const std::vector<std::string>& sessions,
                  const std::vector<int>& steps) {
  const recognition::RecognitionParams params;
  constexpr int kBins = 8;  // neighbour count bins: 0-3, 4-5, 6-7, 8-9, 10-11, 12-13, 14-15, 16+
  const auto bin = [](std::size_t n) {
    return n < 4 ? 0 : std::min<int>(kBins - 1, static_cast<int>(n - 2) / 2);
  };
  long position_hist[4] = {}, correct_per_point = 0;
  long all[kBins] = {}, good[kBins] = {}, border_all = 0, border_good = 0, inner_all = 0, inner_good = 0;
  const int last_wanted = *std::max_element(steps.begin(), steps.end());
  for (const std::string& path : sessions) {
    const bench::TruthSession ts = bench::load_truth_session(path, db, kTool);
    const int last = ts.last_step(last_wanted);
    const std::vector<mapping::StepMaps> maps =
        mapping::map_session(ts.session, recognition::mapping_params_for(params), last);
    for (const int step : steps) {
      if (step > last) continue;
      const mapping::StepMaps& m = maps[static_cast<std::size_t>(step)];
      const geometry::Cloud& cloud = m.cumulative_cloud;
      if (cloud.size() < 3 || m.cumulative_normals.size() != cloud.size()) continue;
      const std::vector<features::Fpfh> feats =
          features::compute_fpfh(cloud, m.cumulative_normals, params.feature_radius);
      const geometry::KdTree tree(cloud);
      const geometry::Pose T_object_world = ts.T_object_world(step);
      long s_all = 0, s_good = 0;
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (bench::all_zero(feats[i])) continue;
        // The position of the first correct candidate in the W list (sorted by feature distance).
        const geometry::Vec3 q = T_object_world * cloud[i];
        const geometry::Cloud& coarse = db.objects[static_cast<std::size_t>(ts.object)].model.coarse_points;
        const std::vector<features::FeatureMatch> near =
            db.feature_index.nearest(feats[i], params.pruning_neighbours);
        int pos = -1, n_correct = 0;
        for (std::size_t j = 0; j < near.size(); ++j)
          if (near[j].ref.object == ts.object &&
              (coarse[static_cast<std::size_t>(near[j].ref.point)] - q).norm() < 0.01) {
            if (pos < 0) pos = static_cast<int>(j);
            ++n_correct;
          }
        const bool ok = pos >= 0;
        if (ok) {
          ++position_hist[pos < 100 ? 0 : pos < 300 ? 1 : pos < 1000 ? 2 : 3];
          correct_per_point += n_correct;
        }
        const int b = bin(tree.within_radius(cloud[i], params.feature_radius).size());
        ++all[b];
        good[b] += ok ? 1 : 0;
        const bool border = m.cumulative_boundary.size() == cloud.size() && m.cumulative_boundary[i] != 0;
        (border ? border_all : inner_all) += 1;
        (border ? border_good : inner_good) += ok ? 1 : 0;
        ++s_all;
        s_good += ok ? 1 : 0;
      }
      std::printf("%-18s step %2d: %4ld of %4ld points correct (%.0f %%)\n", ts.name().c_str(), step, s_good,
                  s_all, 100.0 * s_good / std::max(1L, s_all));
      std::fflush(stdout);
    }
  }
  const char* names[kBins] = {"0-3", "4-5", "6-7", "8-9", "10-11", "12-13", "14-15", "16+"};
  std::printf("\nneighbours within feature_radius: points, correct among W, share\n");
  for (int b = 0; b < kBins; ++b)
    std::printf("  %-6s %6ld %6ld %5.1f %%\n", names[b], all[b], good[b],
                100.0 * good[b] / std::max(1L, all[b]));
  std::printf("patch border: %ld of %ld (%.1f %%); interior: %ld of %ld (%.1f %%)\n", border_good, border_all,
              100.0 * border_good / std::max(1L, border_all), inner_good, inner_all,
              100.0 * inner_good / std::max(1L, inner_all));
  const long n_ok = position_hist[0] + position_hist[1] + position_hist[2] + position_hist[3];
  std::printf(
      "first correct candidate at W position <100: %ld, 100-299: %ld, 300-999: %ld, 1000+: %ld; "
      "correct candidates per such point: %.1f\n",
      position_hist[0], position_hist[1], position_hist[2], position_hist[3],
      static_cast<double>(correct_per_point) / std::max(1L, n_ok));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string db_path;
  std::vector<int> steps{1, 3, 5, 7};
  std::vector<Variant> variants{{"defaults", {}}};
  std::vector<std::string> sessions;
  bool points_mode = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--db" && i + 1 < argc) {
      db_path = argv[++i];
    } else if (a == "--steps" && i + 1 < argc) {
      steps.clear();
      for (const std::string& s : split(argv[++i], ',')) steps.push_back(std::stoi(s));
    } else if (a == "--variant" && i + 1 < argc) {
      Variant v{argv[++i], {}};
      for (const std::string& kv : split(v.name, ','))
        if (Status st = recognition::set_param(v.params, kv); !st) bench::die(kTool, st.error().message);
      variants.push_back(v);
    } else if (a == "--points" && i + 1 < argc) {
      points_mode = std::string(argv[++i]) != "0";
    } else if (a.rfind("--", 0) == 0) {
      bench::die(kTool, "unknown option " + a);
    } else {
      sessions.push_back(a);
    }
  }
  if (db_path.empty() || sessions.empty())
    bench::die(kTool,
               "usage: bench_ransac_proposals --db DB [--steps 1,3] [--variant k=v,k=v]... SESSION...");
  auto db = database::load_database(db_path);
  if (!db) bench::die(kTool, db.error().message);
  const int last_wanted = *std::max_element(steps.begin(), steps.end());

  if (points_mode) return points_report(*db, sessions, steps);
  std::vector<Totals> totals(variants.size());
  std::printf("%-18s %4s | per variant: true regs / near regs / best near rank (admitted) / ms\n", "object",
              "step");
  for (const std::string& path : sessions) {
    const bench::TruthSession ts = bench::load_truth_session(path, *db, kTool);
    const mapping::MappingParams mp = recognition::mapping_params_for(variants.front().params);
    const int last = ts.last_step(last_wanted);
    const std::vector<mapping::StepMaps> maps = mapping::map_session(ts.session, mp, last);
    const database::DatabaseObject& obj = db->objects[static_cast<std::size_t>(ts.object)];
    for (const int step : steps) {
      if (step > last) continue;
      const mapping::StepMaps& m = maps[static_cast<std::size_t>(step)];
      if (m.cumulative_cloud.size() < 3) continue;
      const geometry::Pose T_true = ts.session.ground_truth.T_world_object[static_cast<std::size_t>(step)];
      std::printf("%-18s %4d |", ts.name().c_str(), step);
      for (std::size_t v = 0; v < variants.size(); ++v) {
        const recognition::RecognitionParams& params = variants[v].params;
        recognition::BatchRansacInput in{m.cumulative_cloud, m.free_space_cloud};
        if (params.tactile_normals && m.cumulative_normals.size() == m.cumulative_cloud.size())
          in.normals = &m.cumulative_normals;
        const std::uint64_t seed = ts.session.metadata.seed * 1000003ull + static_cast<std::uint64_t>(step);
        const auto t0 = std::chrono::steady_clock::now();
        const std::vector<recognition::Hypothesis> hyps =
            recognition::batch_ransac(in, *db, params, seed, nullptr, nullptr, 2);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        Totals& t = totals[v];
        ++t.cases;
        t.seconds += s;
        t.hypotheses += static_cast<long>(hyps.size());
        int n_true = 0, n_near = 0, best_near = -1, best_near_admitted = -1;
        std::vector<int> per_object(db->objects.size(), 0);
        int admitted_rank = 0;  // rank after the per-object limit
        const int k = params.max_fresh_per_object;
        for (std::size_t r = 0; r < hyps.size(); ++r) {
          const recognition::Hypothesis& h = hyps[r];
          const bool counted = k <= 0 || ++per_object[static_cast<std::size_t>(h.object)] <= k;
          if (h.object == ts.object) {
            ++n_true;
            if (symmetric_error(obj, T_true, h.T_world_object) < kNear) {
              ++n_near;
              if (best_near < 0) best_near = static_cast<int>(r);
              if (best_near_admitted < 0 && counted) best_near_admitted = admitted_rank;
            }
          }
          if (counted) ++admitted_rank;
        }
        t.true_regs += n_true;
        t.near_regs += n_near;
        t.with_true += n_true > 0 ? 1 : 0;
        t.with_near += n_near > 0 ? 1 : 0;
        const bool admitted = best_near_admitted >= 0 && best_near_admitted < 20;
        t.admitted += admitted ? 1 : 0;
        t.in_state += best_near_admitted >= 0 && best_near_admitted < 100 ? 1 : 0;
        std::printf(" %4d %4d %5d(%s) %5.0f |", n_true, n_near, best_near, admitted ? "in" : "--", 1e3 * s);
      }
      std::printf("\n");
      std::fflush(stdout);
    }
  }
  std::printf(
      "\nvariant: cases | with a true-object registration | with a near one | near one admitted (top 20 "
      "after the limit) | in the top 100 | true regs | near regs | hypotheses | mean ms\n");
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const Totals& t = totals[v];
    std::printf("%-50s %3d | %3d | %3d | %3d | %3d | %6ld | %6ld | %7ld | %6.0f\n", variants[v].name.c_str(),
                t.cases, t.with_true, t.with_near, t.admitted, t.in_state, t.true_regs, t.near_regs,
                t.hypotheses, 1e3 * t.seconds / std::max(1, t.cases));
  }
  return 0;
}
