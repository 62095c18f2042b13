// Diagnosis of the underwater preset (docs/accuracy.md, "Session 7: underwater"). Figures only;
// nothing is timed or asserted.
//
//   bench_underwater_diagnose --db DB [--steps 5,10,15] SESSION...
//     facts per session and step: contact points of the step (after the contact threshold), the step's
//     EEF error (believed - true wrist position), PC_cum's size, and how far PC_cum lies from the true
//     object surface taken at the recorded poses and at the true poses; then, for Batch RANSAC's
//     triplets (the sampler's rule: three PC_cum points pairwise >= triplet_min_dist), the share whose
//     three points come from one step's Tactile Image and the share whose pairwise distances agree with
//     the true ones within triplet_dist_tol (what triplet registration needs to register the truth);
//     and the share of PC_cum points whose W nearest database features hold a correct correspondence
//     (the true object's coarse point within 1 cm of the point's true position, not its recorded one).
//
//   bench_underwater_diagnose --rewrite OUTDIR --eef-scale S SESSION...
//     writes a copy of each session with every recorded pose (wrist, sensors, free space) moved to
//     T_true + S (T_believed - T_true), i.e. the EEF error scaled by S (0: the true poses, an oracle
//     without the error). `haptoscope eval` on the copies measures what the error costs.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench/truth_sessions.hpp"
#include "core/database/database.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/mapping/step_contacts.hpp"
#include "core/recognition/mapping_params_for.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/session/session_store.hpp"

using namespace haptoscope;

namespace {

constexpr const char* kTool = "bench_underwater_diagnose";
constexpr double kMm = 1e3;

std::vector<int> parse_steps(const std::string& s) {
  std::vector<int> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(std::stoi(item));
  return out;
}

// The world-frame correction of a step that scales its EEF error by `scale`: poses recorded as
// T_believed become C T_believed with C = (T_true + scale (T_believed - T_true)) T_believed^-1. The
// recorder's error is a pure translation in the world frame (sim::sample_eef_error), so C is one too.
geometry::Pose step_correction(const session::Session& s, std::size_t step, double scale) {
  const geometry::Pose& believed = s.steps[step].T_world_eef;
  const geometry::Pose& truth = s.ground_truth.T_world_eef[step];
  geometry::Pose C = geometry::Pose::Identity();
  C.translation() = (scale - 1.0) * (believed.translation() - truth.translation());
  return C;
}

int rewrite(const std::string& out_dir, double scale, const std::vector<std::string>& paths) {
  std::filesystem::create_directories(out_dir);
  for (const std::string& path : paths) {
    auto s = session::read_session(path);
    if (!s) bench::die(kTool, s.error().message);
    if (!s->has_ground_truth || s->ground_truth.T_world_eef.size() != s->steps.size())
      bench::die(kTool, path + ": no ground-truth wrist poses");
    const std::string out = out_dir + "/" + std::filesystem::path(path).filename().string();
    session::SessionMetadata meta = s->metadata;
    meta.notes += " | bench_underwater_diagnose --eef-scale " + std::to_string(scale);
    auto w = session::SessionWriter::create(out, meta, s->sensors, s->ground_truth.object,
                                            s->ground_truth.mesh_path, true);
    if (!w) bench::die(kTool, w.error().message);
    for (std::size_t t = 0; t < s->steps.size(); ++t) {
      session::Step step = s->steps[t];
      const geometry::Pose C = step_correction(*s, t, scale);
      const Eigen::Isometry3f Cf = C.cast<float>();
      step.T_world_eef = C * step.T_world_eef;
      for (session::TactileImage& im : step.images) im.T_world_sensor = C * im.T_world_sensor;
      for (Eigen::Vector3f& p : step.free_space.points) p = Cf * p;
      for (Eigen::Vector3f& p : step.free_space.ray_origins) p = Cf * p;
      for (Eigen::Vector3f& p : step.free_space.ray_ends) p = Cf * p;
      const session::GroundTruthStep truth{s->ground_truth.T_world_object[t], s->ground_truth.T_world_eef[t]};
      if (Status st = (*w)->append_step(step, truth); !st) bench::die(kTool, st.error().message);
    }
    if (Status st = (*w)->close(); !st) bench::die(kTool, st.error().message);
    std::printf("%s\n", out.c_str());
  }
  return 0;
}

// Mean distance of `cloud` (world), taken into the object frame by T_object_world, to the object's fine
// surface.
double mean_surface_distance(const database::DatabaseObject& o, const geometry::Pose& T_object_world,
                             const geometry::Cloud& cloud) {
  if (cloud.empty()) return 0.0;
  double sum = 0.0;
  for (const geometry::Vec3& p : cloud) sum += o.fine_tree.nearest(T_object_world * p).distance;
  return sum / static_cast<double>(cloud.size());
}

// The largest d such that three of `pts` lie pairwise >= d apart (brute force; a pad has <= 72 points).
double widest_triplet(const geometry::Cloud& pts) {
  double best = 0.0;
  for (std::size_t a = 0; a < pts.size(); ++a)
    for (std::size_t b = a + 1; b < pts.size(); ++b) {
      const double ab = (pts[a] - pts[b]).norm();
      if (ab <= best) continue;
      for (std::size_t c = b + 1; c < pts.size(); ++c)
        best = std::max(best, std::min({ab, (pts[a] - pts[c]).norm(), (pts[b] - pts[c]).norm()}));
    }
  return best;
}

int facts(const database::Database& db, const std::vector<std::string>& paths,
          const std::vector<int>& steps) {
  const recognition::RecognitionParams params;
  const mapping::MappingParams mp = recognition::mapping_params_for(params);
  const int last_wanted = *std::max_element(steps.begin(), steps.end());
  std::printf("%-18s %4s | %5s %6s | %5s %7s %7s | %6s %6s %6s | %6s %6s\n", "object", "step", "pts/s",
              "eef mm", "cum", "d rec", "d true", "trip", "1img", "dist ok", "corr", "corrT");
  long tot_trip = 0, tot_one = 0, tot_ok = 0, tot_ok_one = 0, tot_pts = 0, tot_corr = 0, tot_corr_true = 0;
  for (const std::string& path : paths) {
    const bench::TruthSession ts = bench::load_truth_session(path, db, kTool);
    const session::Session& s = ts.session;
    if (s.ground_truth.T_world_eef.size() != s.steps.size())
      bench::die(kTool, path + ": no true wrist poses");
    const int last = ts.last_step(last_wanted);
    const std::vector<mapping::StepMaps> maps = mapping::map_session(s, mp, last);
    const database::DatabaseObject& obj = db.objects[static_cast<std::size_t>(ts.object)];
    // Each step's contact points at the recorded and at the true poses, with the step they came from.
    geometry::Cloud all_rec, all_true;
    std::vector<int> origin;
    int from = 0;
    for (const int step : steps) {
      if (step > last) continue;
      for (; from <= step; ++from) {
        const std::size_t t = static_cast<std::size_t>(from);
        const geometry::Pose C = step_correction(s, t, 0.0);  // recorded -> true
        const geometry::Cloud pts = mapping::step_contact_points(s.steps[t], s.sensors, mp);
        for (const geometry::Vec3& p : pts) {
          all_rec.push_back(p);
          all_true.push_back(C * p);
          origin.push_back(from);
        }
      }
      const std::size_t k = static_cast<std::size_t>(step);
      const std::size_t now = mapping::step_contact_points(s.steps[k], s.sensors, mp).size();
      const double eef =
          (s.steps[k].T_world_eef.translation() - s.ground_truth.T_world_eef[k].translation()).norm();
      const geometry::Pose T_ow = ts.T_object_world(step);
      const geometry::Cloud& cum = maps[k].cumulative_cloud;
      // The cumulative cloud's points, nearest raw point -> its step (voxel centroids mix steps rarely).
      const geometry::KdTree raw_tree(all_rec);
      std::vector<int> cum_origin(cum.size());
      geometry::Cloud cum_true(cum.size());
      for (std::size_t i = 0; i < cum.size(); ++i) {
        const geometry::Neighbour nb = raw_tree.nearest(cum[i]);
        cum_origin[i] = origin[static_cast<std::size_t>(nb.index)];
        cum_true[i] = step_correction(s, static_cast<std::size_t>(cum_origin[i]), 0.0) * cum[i];
      }
      const double d_rec = mean_surface_distance(obj, T_ow, cum);
      const double d_true = mean_surface_distance(obj, T_ow, cum_true);
      // Triplets as Batch RANSAC samples them (uniform, pairwise >= triplet_min_dist).
      std::mt19937_64 rng(1234 + static_cast<std::uint64_t>(step));
      int n_trip = 0, n_one = 0, n_ok = 0, n_ok_one = 0;
      if (cum.size() >= 3) {
        std::uniform_int_distribution<std::size_t> pick(0, cum.size() - 1);
        for (int attempt = 0; attempt < 200000 && n_trip < 2000; ++attempt) {
          const std::size_t a = pick(rng), b = pick(rng), c = pick(rng);
          const double md = params.triplet_min_dist;
          if ((cum[a] - cum[b]).norm() < md || (cum[a] - cum[c]).norm() < md || (cum[b] - cum[c]).norm() < md)
            continue;
          ++n_trip;
          const bool one = cum_origin[a] == cum_origin[b] && cum_origin[a] == cum_origin[c];
          const auto agree = [&](std::size_t i, std::size_t j) {
            return std::abs((cum[i] - cum[j]).norm() - (cum_true[i] - cum_true[j]).norm()) <=
                   params.triplet_dist_tol;
          };
          const bool ok = agree(a, b) && agree(a, c) && agree(b, c);
          n_one += one ? 1 : 0;
          n_ok += ok ? 1 : 0;
          n_ok_one += ok && one ? 1 : 0;
        }
      }
      // Correct correspondences among the W nearest features: at the recorded and at the true position.
      int n_corr = 0, n_corr_true = 0, n_pts = 0;
      if (cum.size() >= 3 && maps[k].cumulative_normals.size() == cum.size()) {
        const std::vector<features::Fpfh> feats =
            features::compute_fpfh(cum, maps[k].cumulative_normals, params.feature_radius);
        for (std::size_t i = 0; i < cum.size(); ++i) {
          if (bench::all_zero(feats[i])) continue;
          ++n_pts;
          n_corr +=
              bench::correct_among_nearest(db, feats[i], ts.object, T_ow * cum[i], params.pruning_neighbours)
                  ? 1
                  : 0;
          n_corr_true += bench::correct_among_nearest(db, feats[i], ts.object, T_ow * cum_true[i],
                                                      params.pruning_neighbours)
                             ? 1
                             : 0;
        }
      }
      tot_trip += n_trip;
      tot_one += n_one;
      tot_ok += n_ok;
      tot_ok_one += n_ok_one;
      tot_pts += n_pts;
      tot_corr += n_corr;
      tot_corr_true += n_corr_true;
      const double tp = std::max(1, n_trip) / 100.0;
      std::printf("%-18s %4d | %5zu %6.1f | %5zu %7.1f %7.1f | %6d %5.1f%% %5.1f%% | %5.1f%% %5.1f%%\n",
                  ts.name().c_str(), step, now, eef * kMm, cum.size(), d_rec * kMm, d_true * kMm, n_trip,
                  n_one / tp, n_ok / tp, 100.0 * n_corr / std::max(1, n_pts),
                  100.0 * n_corr_true / std::max(1, n_pts));
      std::fflush(stdout);
    }
  }
  // Per step: can the step's own patch hold a triplet (pairwise >= 1, 1.5, 2 cm)?
  long n_steps = 0, w10 = 0, w15 = 0, w20 = 0;
  for (const std::string& path : paths) {
    const bench::TruthSession ts = bench::load_truth_session(path, db, kTool);
    const int last = ts.last_step(last_wanted);
    for (int t = 0; t <= last; ++t) {
      const double w = widest_triplet(mapping::step_contact_points(
          ts.session.steps[static_cast<std::size_t>(t)], ts.session.sensors, mp));
      ++n_steps;
      w10 += w >= 0.010 ? 1 : 0;
      w15 += w >= 0.015 ? 1 : 0;
      w20 += w >= 0.020 ? 1 : 0;
    }
  }
  std::printf(
      "\nsteps whose own contact points hold a triplet pairwise >= 1 / 1.5 / 2 cm: %.0f / %.0f / %.0f %% of "
      "%ld\n",
      100.0 * w10 / std::max(1L, n_steps), 100.0 * w15 / std::max(1L, n_steps),
      100.0 * w20 / std::max(1L, n_steps), n_steps);
  std::printf(
      "triplets %ld: from one image %.1f %%, distances within triplet_dist_tol of the truth %.1f %% (of "
      "those "
      "from one image: %.1f %%)\n",
      tot_trip, 100.0 * tot_one / std::max(1L, tot_trip), 100.0 * tot_ok / std::max(1L, tot_trip),
      100.0 * tot_ok_one / std::max(1L, tot_one));
  std::printf(
      "points with a correct correspondence among W: %.1f %% at the recorded position, %.1f %% at the true "
      "one (%ld points)\n",
      100.0 * tot_corr / std::max(1L, tot_pts), 100.0 * tot_corr_true / std::max(1L, tot_pts), tot_pts);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string db_path, out_dir;
  std::vector<int> steps{5, 10, 15};
  double scale = 0.0;
  std::vector<std::string> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--db" && i + 1 < argc) {
      db_path = argv[++i];
    } else if (a == "--steps" && i + 1 < argc) {
      steps = parse_steps(argv[++i]);
    } else if (a == "--rewrite" && i + 1 < argc) {
      out_dir = argv[++i];
    } else if (a == "--eef-scale" && i + 1 < argc) {
      scale = std::stod(argv[++i]);
    } else if (a.rfind("--", 0) == 0) {
      bench::die(kTool, "unknown option " + a);
    } else {
      paths.push_back(a);
    }
  }
  if (paths.empty())
    bench::die(kTool, "usage: --db DB [--steps 5,10,15] SESSION... | --rewrite OUT --eef-scale S SESSION...");
  if (!out_dir.empty()) return rewrite(out_dir, scale, paths);
  if (db_path.empty() || steps.empty()) bench::die(kTool, "--db DB is required for the facts");
  auto db = database::load_database(db_path);
  if (!db) bench::die(kTool, db.error().message);
  return facts(*db, paths, steps);
}
