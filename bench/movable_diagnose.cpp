// Diagnosis of bricpsf-movable on recorded movable sessions (docs/accuracy.md, "Session 5: movable",
// "Session 7: movable": the run part's per-run codes).
// Figures only; nothing is timed or asserted. Per session and step:
//   facts   the step's contact points, validity, the true object motion since the last step, and how
//           well PC_new fits the object at the recorded true pose of this step and of the step before
//           (the pads must read the object at its new pose);
//   oracle  a hypothesis started at the true pose at the first valid step and tracked with the
//           method's motion estimate (ICP of PC_new onto the object from the last pose) and map
//           update: pose error (§11 and ADD-S), the motion estimate's error against the true motion,
//           and the map's alignment (mean distance of its points, taken into the true object frame,
//           to the object surface); beside it the same with no motion estimate (dT = I);
//   run     the method itself (make_recognizer): the rank of the true object in the state, top-1,
//           the true hypothesis's weight, wt_cont, penalty and age, its pose error;
//   ransac  Batch RANSAC on PC_new alone (all N*R registrations kept): registrations of the true
//           object, and of the true object within 1 cm ADD-S / §11 of the true pose.
//
//   bench_movable_diagnose --db DB [--part facts,oracle,run,ransac] [--set name=value]...
//       [--motion icp|map] [--sigma-point M] [--iterations N] [--icp-factor F] [--steps N] SESSION...
// (--steps N: only each session's first N steps.)
// (--motion, --sigma-point, --iterations, --icp-factor: the oracle's motion estimate only.)

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/truth_sessions.hpp"
#include "core/database/database.hpp"
#include "core/engine/engine.hpp"
#include "core/engine/metrics.hpp"
#include "core/engine/session_params.hpp"
#include "core/geometry/voxel_grid.hpp"
#include "core/mapping/contact_normals.hpp"
#include "core/mapping/session_mapper.hpp"
#include "core/mapping/step_contacts.hpp"
#include "core/recognition/batch_ransac.hpp"
#include "core/recognition/evaluation.hpp"
#include "core/recognition/hypothesis_ops.hpp"
#include "core/recognition/icp.hpp"
#include "core/recognition/motion_icp.hpp"
#include "core/recognition/movable_motion.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/recognition/recognizer.hpp"

using namespace haptoscope;

namespace {

constexpr const char* kTool = "bench_movable_diagnose";
constexpr double kMm = 1e3;
constexpr double kDeg = 180.0 / std::numbers::pi;

struct Args {
  std::string db;
  std::set<std::string> parts{"facts", "oracle", "run", "ransac"};
  recognition::RecognitionParams params;
  double icp_factor = 3.0;     // oracle: the ICP limit in multiples of the maximum motion
  std::string motion = "icp";  // oracle: "icp" (point-to-point, the thesis) or "map" (motion_icp.hpp)
  double sigma_point = 0.003;  // oracle, --motion map: MotionIcpParams::sigma_point
  int iterations = 20;         // oracle: ICP iterations
  int max_steps = -1;          // > 0: only the first max_steps steps of each session
  std::vector<std::string> sessions;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--db" && i + 1 < argc) {
      a.db = argv[++i];
    } else if (s == "--part" && i + 1 < argc) {
      a.parts.clear();
      std::stringstream ss(argv[++i]);
      for (std::string p; std::getline(ss, p, ',');) a.parts.insert(p);
    } else if (s == "--set" && i + 1 < argc) {
      if (Status st = recognition::set_param(a.params, argv[++i]); !st) bench::die(kTool, st.error().message);
    } else if (s == "--motion" && i + 1 < argc) {
      a.motion = argv[++i];
    } else if (s == "--sigma-point" && i + 1 < argc) {
      a.sigma_point = std::stod(argv[++i]);
    } else if (s == "--iterations" && i + 1 < argc) {
      a.iterations = std::stoi(argv[++i]);
    } else if (s == "--steps" && i + 1 < argc) {
      a.max_steps = std::stoi(argv[++i]);
    } else if (s == "--icp-factor" && i + 1 < argc) {
      a.icp_factor = std::stod(argv[++i]);
    } else if (s.rfind("--", 0) == 0) {
      bench::die(kTool, "unknown option " + s);
    } else {
      a.sessions.push_back(s);
    }
  }
  if (a.db.empty() || a.sessions.empty())
    bench::die(
        kTool,
        "usage: bench_movable_diagnose --db DB [--part facts,oracle,run,ransac] [--set k=v]... SESSION...");
  return a;
}

// Mean distance of `world` points, taken into the object frame by T_world_object^-1, to the object's
// fine cloud (exact nearest neighbour).
double mean_surface_distance(const geometry::Cloud& world, const database::DatabaseObject& o,
                             const geometry::Pose& T_world_object) {
  if (world.empty()) return 0.0;
  const geometry::Pose inv = T_world_object.inverse();
  double sum = 0.0;
  for (const geometry::Vec3& p : world) sum += o.fine_tree.nearest(inv * p).distance;
  return sum / static_cast<double>(world.size());
}

double angle(const geometry::Pose& T) { return geometry::rotation_angle(T.linear()); }

// Oracle totals over all sessions: tracked steps, sums of the pose error, ADD-S, dT error (m, rad).
struct OracleTotals {
  int steps = 0;
  double pose = 0, adds = 0, dt = 0, dr = 0, still_pose = 0;
  int pose_below_1cm = 0;
} g_oracle;

// Run totals per step: runs, top-1 correct, true object in the state, correct with pose error <= 1 cm.
struct RunTotals {
  std::vector<int> runs, correct, in_state, correct_1cm;
  std::vector<double> pose;  // summed §11 pose error of the correct runs
  void grow(std::size_t k) {
    if (runs.size() > k) return;
    runs.resize(k + 1), correct.resize(k + 1), in_state.resize(k + 1), correct_1cm.resize(k + 1),
        pose.resize(k + 1);
  }
} g_run;

// Batch RANSAC totals: steps, steps with a true-object registration, with one within 1 cm ADD-S
// (raw + PCA normals, raw + pad normals).
// Lineage of the near-true hypotheses (true object, ADD-S < 1 cm) in the run part, over all runs:
// run-steps by state code, near proposals that entered the state, and what became of them one step
// later (kept near, drifted beyond 1 cm while in the state, dropped by the resampling).
struct TrackTotals {
  int codes[5] = {0, 0, 0, 0, 0};  // '.', 'x', 'n', 't', 'T' (see track_code())
  int entered = 0, kept = 0, drifted = 0, dropped = 0;
  int runs_never_near = 0, runs_near_lost = 0, runs_near_not_top = 0, runs_top_at_end = 0;
} g_track;

struct RansacTotals {
  int steps = 0, true_a = 0, near_a = 0, true_b = 0, near_b = 0;
} g_ransac;

struct Session {
  bench::TruthSession ts;
  std::vector<geometry::Cloud> pc_new;  // per step (raw, as the engine gives it), empty when invalid
};

void facts(const Session& s, const database::Database& db, const mapping::MappingParams& mp) {
  const auto& gt = s.ts.session.ground_truth.T_world_object;
  const database::DatabaseObject& o = db.objects[static_cast<std::size_t>(s.ts.object)];
  std::printf("  facts: step valid pts motion(mm,deg) | fit@T_t fit@T_t-1 (mm)\n");
  for (std::size_t k = 0; k < s.ts.session.steps.size(); ++k) {
    const session::Step& st = s.ts.session.steps[k];
    const geometry::Cloud pts = mapping::step_contact_points(st, s.ts.session.sensors, mp);
    const geometry::Pose M = k == 0 ? geometry::Pose::Identity() : gt[k] * gt[k - 1].inverse();
    const double fit_now = mean_surface_distance(pts, o, gt[k]);
    const double fit_prev = k == 0 ? 0.0 : mean_surface_distance(pts, o, gt[k - 1]);
    std::printf("   %3zu %d %4zu  %5.1f %4.1f | %5.2f %5.2f\n", k, st.valid ? 1 : 0, pts.size(),
                kMm * (gt[k].translation() - (k == 0 ? gt[k] : gt[k - 1]).translation()).norm(),
                kDeg * angle(M), kMm * fit_now, kMm * fit_prev);
  }
}

void oracle(const Session& s, const database::Database& db, const recognition::RecognitionParams& params,
            const Args& args) {
  const auto& gt = s.ts.session.ground_truth.T_world_object;
  const database::DatabaseObject& o = db.objects[static_cast<std::size_t>(s.ts.object)];
  // The method's own limits and prior (movable_motion.hpp), with the oracle's overrides.
  recognition::IcpParams icp = recognition::movable_icp_params(params, args.icp_factor);
  icp.max_iterations = args.iterations;
  recognition::MotionIcpParams mip = recognition::motion_icp_params(params, icp);
  mip.sigma_point = args.sigma_point;
  const recognition::EvaluationParams ev = recognition::evaluation_params(params);
  struct Track {
    geometry::Pose T;
    geometry::Cloud map;
    int last = -1;
  } icp_track, still;
  std::printf(
      "  oracle: step | ICP: pose(mm) ADD-S(mm) dT-err(mm,deg) map-align(mm) wt_cont lnwt | dT=I: pose(mm) "
      "map-align(mm)\n");
  for (std::size_t k = 0; k < s.pc_new.size(); ++k) {
    const geometry::Cloud& pc = s.pc_new[k];
    if (pc.empty()) continue;
    if (icp_track.last < 0) {
      icp_track = {gt[k], geometry::voxel_grid_filter(pc, params.voxel_leaf), static_cast<int>(k)};
      still = icp_track;
      continue;
    }
    const recognition::IcpResult r =
        args.motion == "map"
            ? recognition::align_motion_icp(pc, o.fine_tree, o.model.fine_normals, icp_track.T, mip)
            : recognition::field_ops().refine(db, s.ts.object, pc, icp_track.T, icp);
    const geometry::Pose dT = r.correction;
    // The true motion since the hypothesis' last update, in the world frame (T <- M T).
    const geometry::Pose M = gt[k] * gt[static_cast<std::size_t>(icp_track.last)].inverse();
    // dT's error as the pose error it causes on the object at its previous true pose.
    const geometry::Pose prev = gt[static_cast<std::size_t>(icp_track.last)];
    const double dT_err = engine::pose_error(o.model.fine_points, M * prev, dT * prev);
    const double dR_err = angle(M.inverse() * dT);
    geometry::Cloud merged;
    for (const geometry::Vec3& p : icp_track.map) merged.push_back(dT * p);
    merged.insert(merged.end(), pc.begin(), pc.end());
    icp_track.map = geometry::voxel_grid_filter(merged, params.voxel_leaf);
    icp_track.T = r.T_world_object;
    icp_track.last = static_cast<int>(k);
    geometry::Cloud merged_still = still.map;
    merged_still.insert(merged_still.end(), pc.begin(), pc.end());
    still.map = geometry::voxel_grid_filter(merged_still, params.voxel_leaf);
    const recognition::Evaluation e =
        recognition::field_ops().evaluate(db, s.ts.object, icp_track.T, {icp_track.map, {}, nullptr}, ev);
    const double pe = engine::pose_error(o.model.fine_points, gt[k], icp_track.T);
    ++g_oracle.steps;
    g_oracle.pose += pe;
    g_oracle.pose_below_1cm += pe <= 0.01 ? 1 : 0;
    g_oracle.adds += engine::symmetric_pose_error(o.model.fine_points, o.fine_tree, gt[k], icp_track.T);
    g_oracle.dt += dT_err;
    g_oracle.dr += dR_err;
    g_oracle.still_pose += engine::pose_error(o.model.fine_points, gt[k], still.T);
    std::printf("   %3zu | %6.1f %6.1f %6.1f %5.1f %6.2f %.6f %9.6f | %6.1f %6.2f\n", k,
                kMm * engine::pose_error(o.model.fine_points, gt[k], icp_track.T),
                kMm * engine::symmetric_pose_error(o.model.fine_points, o.fine_tree, gt[k], icp_track.T),
                kMm * dT_err, kDeg * dR_err, kMm * mean_surface_distance(icp_track.map, o, gt[k]), e.wt_cont,
                e.log_weight, kMm * engine::pose_error(o.model.fine_points, gt[k], still.T),
                kMm * mean_surface_distance(still.map, o, gt[k]));
  }
}

// One run-step of the state: '.' the true object is not in the state, 'x' it is but no hypothesis of it
// is within 1 cm ADD-S of the true pose, 'n' a near one is (not top-1), 't' top-1 is the true object
// but not near, 'T' top-1 is the true object and near.
char track_code(bool in_state, bool near_in_state, bool top_true, bool top_near) {
  if (top_true) return top_near ? 'T' : 't';
  if (near_in_state) return 'n';
  return in_state ? 'x' : '.';
}
int code_index(char c) {
  const std::string codes = ".xntT";
  return static_cast<int>(codes.find(c));
}

void run(const Session& s, const database::Database& db, const recognition::RecognitionParams& params) {
  const auto& gt = s.ts.session.ground_truth.T_world_object;
  const database::DatabaseObject& o = db.objects[static_cast<std::size_t>(s.ts.object)];
  // As the engine runs it: the session-dependent defaults resolved (engine/session_params.hpp).
  auto rec = recognition::make_recognizer(
      recognition::Method::bricpsf_movable, db,
      engine::effective_params(params, recognition::Method::bricpsf_movable, s.ts.session.metadata),
      s.ts.session.metadata.seed);
  std::printf(
      "  run: step | top1 object w wt_cont age moved(mm) turned(deg) | true: rank n(true) w wt_cont pen age "
      "moved turned pose(mm) ADD-S(mm) map-align(mm) mapN\n");
  const geometry::Cloud empty;
  std::string codes;
  std::string objects_in_state;        // distinct objects in the state per step
  std::set<std::int64_t> near_before;  // ids of the near-true hypotheses after the previous step
  std::vector<int> entered_at;         // steps at which a near-true new hypothesis entered the state
  int lost = 0;
  std::map<std::int64_t, geometry::Pose> pose_before;  // id -> pose after the previous step
  // The motion estimate of hypothesis `h` this step: translation of its origin (mm) and rotation (deg);
  // -1 when it is new.
  const auto motion_of = [&](const recognition::Hypothesis& h, double& moved, double& turned) {
    moved = turned = -1.0;
    const auto it = pose_before.find(h.id);
    if (it == pose_before.end()) return;
    moved = kMm * (h.T_world_object.translation() - it->second.translation()).norm();
    turned = kDeg * angle(h.T_world_object * it->second.inverse());
  };
  for (std::size_t k = 0; k < s.pc_new.size(); ++k) {
    recognition::StepInput in;
    in.step = static_cast<int>(k);
    in.valid = s.ts.session.steps[k].valid;
    in.contact_cloud = &empty;
    in.free_cloud = &empty;
    in.new_points = &s.pc_new[k];
    const recognition::StepOutput out = rec->step(in, nullptr);
    if (out.ranked.empty()) {
      std::printf("   %3zu | (empty state)\n", k);
      continue;
    }
    const recognition::Hypothesis& top = out.ranked.front().hypothesis;
    {
      std::set<std::int64_t> near_now, in_state_ids;
      std::set<int> objects;
      for (const recognition::TrackedHypothesis& th : out.ranked) objects.insert(th.hypothesis.object);
      objects_in_state += (objects_in_state.empty() ? "" : " ") + std::to_string(objects.size());
      bool in_state = false, entered = false;
      for (const recognition::TrackedHypothesis& th : out.ranked) {
        const recognition::Hypothesis& h = th.hypothesis;
        in_state_ids.insert(h.id);
        if (h.object != s.ts.object) continue;
        in_state = true;
        if (engine::symmetric_pose_error(o.model.fine_points, o.fine_tree, gt[k], h.T_world_object) >= 0.01)
          continue;
        near_now.insert(h.id);
        if (h.origin_step == static_cast<int>(k) && h.origin == recognition::HypothesisOrigin::ransac) {
          entered = true;
          ++g_track.entered;
        }
      }
      if (in.valid && !s.pc_new[k].empty())
        for (const std::int64_t id : near_before) {
          if (near_now.count(id))
            ++g_track.kept;
          else if (in_state_ids.count(id))
            ++g_track.drifted;
          else
            ++g_track.dropped, ++lost;
        }
      if (entered) entered_at.push_back(static_cast<int>(k));
      const bool top_true = top.object == s.ts.object;
      const char c =
          track_code(in_state, !near_now.empty(), top_true, top_true && near_now.count(top.id) > 0);
      codes.push_back(c);
      ++g_track.codes[code_index(c)];
      near_before = std::move(near_now);
    }
    int rank = -1, n_true = 0;
    for (std::size_t i = 0; i < out.ranked.size(); ++i)
      if (out.ranked[i].hypothesis.object == s.ts.object) {
        if (rank < 0) rank = static_cast<int>(i);
        ++n_true;
      }
    g_run.grow(k);
    ++g_run.runs[k];
    g_run.in_state[k] += rank >= 0 ? 1 : 0;
    if (rank == 0) {
      const double pe = engine::pose_error(o.model.fine_points, gt[k], top.T_world_object);
      ++g_run.correct[k];
      g_run.correct_1cm[k] += pe <= 0.01 ? 1 : 0;
      g_run.pose[k] += pe;
    }
    double top_moved = -1, top_turned = -1;
    motion_of(top, top_moved, top_turned);
    std::printf("   %3zu | %-22s %.5f %.5f %2d %5.1f %5.1f |", k,
                db.objects[static_cast<std::size_t>(top.object)].info.name.c_str(), top.evaluation.weight,
                top.evaluation.wt_cont, static_cast<int>(k) - top.origin_step, top_moved, top_turned);
    const auto remember = [&] {
      pose_before.clear();
      for (const recognition::TrackedHypothesis& th : out.ranked)
        pose_before[th.hypothesis.id] = th.hypothesis.T_world_object;
    };
    if (rank < 0) {
      std::printf(" rank -1\n");
      remember();
      continue;
    }
    const recognition::TrackedHypothesis& th = out.ranked[static_cast<std::size_t>(rank)];
    const recognition::Hypothesis& h = th.hypothesis;
    double moved = -1, turned = -1;
    motion_of(h, moved, turned);
    remember();
    std::printf(" %3d %3d %.5f %.5f %.3f %2d %5.1f %5.1f %6.1f %6.1f %6.2f %4zu\n", rank, n_true,
                h.evaluation.weight, h.evaluation.wt_cont, h.evaluation.weight / h.evaluation.wt_cont,
                static_cast<int>(k) - h.origin_step, moved, turned,
                kMm * engine::pose_error(o.model.fine_points, gt[k], h.T_world_object),
                kMm * engine::symmetric_pose_error(o.model.fine_points, o.fine_tree, gt[k], h.T_world_object),
                kMm * mean_surface_distance(th.map, o, gt[k]), th.map.size());
  }
  std::string entered;
  for (const int k : entered_at) {
    if (!entered.empty()) entered.push_back(',');
    entered.append(std::to_string(k));
  }
  std::printf(
      "  track: %s | near proposals entered at steps [%s], near hypotheses dropped %d | objects in the state "
      "per step: %s\n",
      codes.c_str(), entered.c_str(), lost, objects_in_state.c_str());
  const bool ever_near = codes.find_first_of("nT") != std::string::npos;
  if (!codes.empty() && codes.back() == 'T')
    ++g_track.runs_top_at_end;
  else if (!ever_near)
    ++g_track.runs_never_near;
  else if (codes.back() == 'n')
    ++g_track.runs_near_not_top;
  else
    ++g_track.runs_near_lost;
}

void ransac(const Session& s, const database::Database& db, const recognition::RecognitionParams& params,
            const mapping::MappingParams& mp) {
  const auto& gt = s.ts.session.ground_truth.T_world_object;
  const database::DatabaseObject& o = db.objects[static_cast<std::size_t>(s.ts.object)];
  recognition::RecognitionParams rp = params;
  rp.use_free_space = false;
  rp.num_triplets = params.num_triplets_movable;
  std::printf(
      "  ransac (N=%d, R=%d): step | raw+PCA: hyps true true<1cm(ADD-S) true<1cm(§11) best-rank | raw+pad "
      "normals: same\n",
      rp.num_triplets, rp.registrations_per_triplet);
  const geometry::Cloud no_free;
  for (std::size_t k = 0; k < s.pc_new.size(); ++k) {
    if (s.pc_new[k].empty()) continue;
    const auto count = [&](const std::vector<recognition::Hypothesis>& hyps, int& n_true, int& near_s,
                           int& near_p, int& best) {
      n_true = near_s = near_p = 0;
      best = -1;
      for (std::size_t i = 0; i < hyps.size(); ++i) {
        if (hyps[i].object != s.ts.object) continue;
        ++n_true;
        if (best < 0) best = static_cast<int>(i);
        if (engine::symmetric_pose_error(o.model.fine_points, o.fine_tree, gt[k], hyps[i].T_world_object) <
            0.01)
          ++near_s;
        if (engine::pose_error(o.model.fine_points, gt[k], hyps[i].T_world_object) < 0.01) ++near_p;
      }
    };
    const std::uint64_t seed = 12345 + k;
    recognition::BatchRansacInput raw{s.pc_new[k], no_free};
    const std::vector<recognition::Hypothesis> a =
        recognition::batch_ransac(raw, db, rp, seed, nullptr, nullptr, 2);
    // The same raw points with the pad normals (mapping::step_contact_samples, the static methods' r3
    // normals).
    const mapping::ContactSamples samples =
        mapping::step_contact_samples(s.ts.session.steps[k], s.ts.session.sensors, mp);
    const geometry::Cloud& vox = samples.points;
    recognition::BatchRansacInput pad{samples.points, no_free};
    pad.normals = &samples.normals;
    const std::vector<recognition::Hypothesis> b =
        recognition::batch_ransac(pad, db, rp, seed, nullptr, nullptr, 2);
    int t1, s1, p1, b1, t2, s2, p2, b2;
    count(a, t1, s1, p1, b1);
    count(b, t2, s2, p2, b2);
    ++g_ransac.steps;
    g_ransac.true_a += t1 > 0 ? 1 : 0;
    g_ransac.near_a += s1 > 0 ? 1 : 0;
    g_ransac.true_b += t2 > 0 ? 1 : 0;
    g_ransac.near_b += s2 > 0 ? 1 : 0;
    std::printf("   %3zu | %5zu %4d %4d %4d %5d | %4zu pts %5zu %4d %4d %4d %5d\n", k, a.size(), t1, s1, p1,
                b1, vox.size(), b.size(), t2, s2, p2, b2);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Args args = parse(argc, argv);
  auto db = database::load_database(args.db);
  if (!db) bench::die(kTool, db.error().message);
  const mapping::MappingParams mp = engine::mapping_params_for(args.params);
  for (const std::string& path : args.sessions) {
    Session s{bench::load_truth_session(path, *db, kTool), {}};
    if (args.max_steps > 0 && s.ts.session.steps.size() > static_cast<std::size_t>(args.max_steps))
      s.ts.session.steps.resize(static_cast<std::size_t>(args.max_steps));
    for (const session::Step& st : s.ts.session.steps)
      s.pc_new.push_back(st.valid ? mapping::step_contact_points(st, s.ts.session.sensors, mp)
                                  : geometry::Cloud{});
    std::printf("%s (%s, %zu steps, seed %llu)\n", path.c_str(), s.ts.name().c_str(),
                s.ts.session.steps.size(), static_cast<unsigned long long>(s.ts.session.metadata.seed));
    if (args.parts.count("facts")) facts(s, *db, mp);
    if (args.parts.count("oracle")) oracle(s, *db, args.params, args);
    if (args.parts.count("run")) run(s, *db, args.params);
    if (args.parts.count("ransac")) ransac(s, *db, args.params, mp);
    std::fflush(stdout);
  }
  for (std::size_t k = 0; k < g_run.runs.size(); ++k)
    std::printf(
        "run total step %2zu: %d runs, top-1 correct %d, true in state %d, correct within 1 cm %d, "
        "mean pose error of the correct %.1f mm\n",
        k, g_run.runs[k], g_run.correct[k], g_run.in_state[k], g_run.correct_1cm[k],
        g_run.correct[k] > 0 ? kMm * g_run.pose[k] / g_run.correct[k] : 0.0);
  if (!g_run.runs.empty())
    std::printf(
        "track total: run-steps '.' %d (true object not in the state), 'x' %d (in it, none within 1 cm "
        "ADD-S), 'n' %d (near, not top-1), 't' %d (top-1, not near), 'T' %d (top-1 and near); near "
        "proposals entered %d; a step later near hypotheses kept %d, drifted %d, dropped %d; runs at "
        "the last step: top-1 near %d, near in the state not top-1 %d, near once then lost %d, never "
        "near %d\n",
        g_track.codes[0], g_track.codes[1], g_track.codes[2], g_track.codes[3], g_track.codes[4],
        g_track.entered, g_track.kept, g_track.drifted, g_track.dropped, g_track.runs_top_at_end,
        g_track.runs_near_not_top, g_track.runs_near_lost, g_track.runs_never_near);
  if (g_ransac.steps > 0)
    std::printf(
        "ransac total: %d valid steps; true object registered: raw+PCA %d, raw+pad %d; within 1 cm "
        "ADD-S: raw+PCA %d, raw+pad %d\n",
        g_ransac.steps, g_ransac.true_a, g_ransac.true_b, g_ransac.near_a, g_ransac.near_b);
  if (g_oracle.steps > 0) {
    const double n = g_oracle.steps;
    std::printf(
        "oracle total: %d tracked steps, mean pose error %.1f mm (%.0f %% <= 1 cm), ADD-S %.1f mm, "
        "dT error %.1f mm / %.1f deg; dT = I: pose error %.1f mm\n",
        g_oracle.steps, kMm * g_oracle.pose / n, 100.0 * g_oracle.pose_below_1cm / n, kMm * g_oracle.adds / n,
        kMm * g_oracle.dt / n, kDeg * g_oracle.dr / n, kMm * g_oracle.still_pose / n);
  }
  return 0;
}
