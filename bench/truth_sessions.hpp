#pragma once
// Shared by the benches that measure input features against the ground truth of recorded sessions
// (bench_query_normals, bench_feature_rank): the command line (--db DB [--step K] [--w W] ...
// SESSION...), the sessions with ground truth and their object's index in the database, and a
// cumulative point's true database correspondence at the true pose. Figures only; nothing is timed.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "core/database/database.hpp"
#include "core/features/fpfh.hpp"
#include "core/session/session_store.hpp"

namespace haptoscope::bench {

[[noreturn]] inline void die(const std::string& tool, const std::string& message) {
  std::fprintf(stderr, "%s: %s\n", tool.c_str(), message.c_str());
  std::exit(1);
}

// --db DB, then `numeric` options (--name VALUE, defaults given), the rest are session paths.
struct BenchArgs {
  std::string db;
  std::map<std::string, double> options;
  std::vector<std::string> sessions;
  [[nodiscard]] int integer(const std::string& name) const { return static_cast<int>(options.at(name)); }
};

inline BenchArgs parse_bench_args(int argc, char** argv, const std::string& tool, const std::string& usage,
                                  std::map<std::string, double> numeric) {
  BenchArgs a;
  a.options = std::move(numeric);
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--db" && i + 1 < argc) {
      a.db = argv[++i];
    } else if (s.rfind("--", 0) == 0 && a.options.count(s.substr(2)) != 0 && i + 1 < argc) {
      char* end = nullptr;
      const double v = std::strtod(argv[++i], &end);
      if (end == argv[i] || *end != '\0') die(tool, s + ": expected a number, got " + argv[i]);
      a.options[s.substr(2)] = v;
    } else if (s.rfind("--", 0) == 0) {
      die(tool, "unknown option " + s + " (usage: " + usage + ")");
    } else {
      a.sessions.push_back(s);
    }
  }
  if (a.db.empty() || a.sessions.empty()) die(tool, "usage: " + usage);
  return a;
}

struct TruthSession {
  session::Session session;
  int object = -1;  // the true object's index in the database
  [[nodiscard]] const std::string& name() const { return session.ground_truth.object; }
  // The last step to use: `step` clamped to the session, or its last step when step < 0.
  [[nodiscard]] int last_step(int step) const {
    const int n = static_cast<int>(session.steps.size());
    return step < 0 ? n - 1 : std::min(step, n - 1);
  }
  [[nodiscard]] geometry::Pose T_object_world(int step) const {
    return session.ground_truth.T_world_object[static_cast<std::size_t>(step)].inverse();
  }
};

// Dies naming the file when it cannot be read, has no ground truth or its object is not in `db`.
inline TruthSession load_truth_session(const std::string& path, const database::Database& db,
                                       const std::string& tool) {
  auto s = session::read_session(path);
  if (!s) die(tool, s.error().message);
  if (!s->has_ground_truth) die(tool, path + ": no ground truth");
  const auto obj = db.find(s->ground_truth.object);
  if (!obj) die(tool, path + ": object " + s->ground_truth.object + " not in the database");
  return TruthSession{std::move(*s), static_cast<int>(*obj)};
}

// The true object's coarse point (the points with database features) nearest to `q_object` (object
// frame), if it lies within `max_distance`; -1 otherwise.
inline int true_coarse_point(const database::Database& db, int object, const geometry::Vec3& q_object,
                             double max_distance) {
  const geometry::Cloud& coarse = db.objects[static_cast<std::size_t>(object)].model.coarse_points;
  int best = -1;
  double best_d = max_distance;
  for (std::size_t i = 0; i < coarse.size(); ++i) {
    const double d = (coarse[i] - q_object).norm();
    if (d <= best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

// Batch RANSAC's pruning can find the pose from this point: among the W nearest database features of
// `feature` is one of the true object's coarse points within `max_distance` of `q_object`.
inline bool correct_among_nearest(const database::Database& db, const features::Fpfh& feature, int object,
                                  const geometry::Vec3& q_object, int w, double max_distance = 0.01) {
  const geometry::Cloud& coarse = db.objects[static_cast<std::size_t>(object)].model.coarse_points;
  for (const features::FeatureMatch& m : db.feature_index.nearest(feature, w))
    if (m.ref.object == object &&
        (coarse[static_cast<std::size_t>(m.ref.point)] - q_object).norm() < max_distance)
      return true;
  return false;
}

// Thesis §9.1.3: the rank of the true database point (object, point) among all database features by
// feature distance to `query`: 1 + the number of database features strictly closer.
inline long true_point_rank(const database::Database& db, const features::Fpfh& query, int object,
                            int point) {
  const double d_true = features::feature_distance(
      query, db.objects[static_cast<std::size_t>(object)].model.features[static_cast<std::size_t>(point)]);
  long closer = 0;
  for (const database::DatabaseObject& o : db.objects)
    for (const features::Fpfh& f : o.model.features)
      closer += features::feature_distance(query, f) < d_true ? 1 : 0;
  return closer + 1;
}

[[nodiscard]] inline bool all_zero(const features::Fpfh& f) {
  for (float v : f)
    if (v != 0.0f) return false;
  return true;
}

}  // namespace haptoscope::bench
