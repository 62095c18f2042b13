#include "core/annotation/annotated_session.hpp"

#include <cstdio>

#include "core/session/results_store.hpp"

namespace haptoscope::annotation {
namespace {

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ULL;
  void add(std::int64_t v) {
    for (int i = 0; i < 8; ++i) {
      h ^= static_cast<std::uint64_t>(v >> (8 * i)) & 0xffU;
      h *= 1099511628211ULL;
    }
  }
};

// The validity the annotations give a step (nullopt: the recorder's verdict stands).
std::optional<bool> annotated_validity(const Annotations& a, int step) {
  auto it = a.step_labels.find(step);
  if (it == a.step_labels.end()) return std::nullopt;
  if (it->second == kLabelInvalid) return false;
  if (it->second == kLabelValid) return true;
  return std::nullopt;
}

}  // namespace

std::optional<session::GroundTruth> effective_ground_truth(const session::Session& session,
                                                           const Annotations& a) {
  if (!a.ground_truth_object) {
    if (session.has_ground_truth) return session.ground_truth;
    return std::nullopt;
  }
  const std::size_t n = session.steps.size();
  if (!session.has_ground_truth && a.ground_truth_poses.size() != n) return std::nullopt;
  session::GroundTruth out;
  if (session.has_ground_truth) {
    out = session.ground_truth;
  } else {
    out.T_world_object.assign(n, geometry::Pose::Identity());
    for (const session::Step& s : session.steps) out.T_world_eef.push_back(s.T_world_eef);
  }
  if (out.object != *a.ground_truth_object) out.mesh_path.clear();
  out.object = *a.ground_truth_object;
  for (const auto& [step, T] : a.ground_truth_poses)
    if (step >= 0 && static_cast<std::size_t>(step) < out.T_world_object.size())
      out.T_world_object[static_cast<std::size_t>(step)] = T;
  return out;
}

session::Session annotated_session(const session::Session& session, const Annotations& a) {
  session::Session out = session;
  for (session::Step& step : out.steps) {
    if (auto v = annotated_validity(a, step.index)) step.valid = *v;
    for (session::TactileImage& image : step.images) {
      auto it = a.sensel_masks.find(image.sensor_id);
      if (it == a.sensel_masks.end()) continue;
      for (int j : it->second)
        if (j >= 0 && static_cast<std::size_t>(j) < image.signals.size())
          image.signals[static_cast<std::size_t>(j)] = 0.0f;
    }
  }
  if (auto truth = effective_ground_truth(session, a)) {
    out.ground_truth = std::move(*truth);
    out.has_ground_truth = true;
  }
  return out;
}

std::string results_hash(const session::Session& session, const Annotations& a) {
  Fnv1a f;
  bool any = false;
  for (const session::Step& step : session.steps) {
    const auto v = annotated_validity(a, step.index);
    if (!v || *v == step.valid) continue;
    f.add(1);
    f.add(step.index);
    f.add(*v ? 1 : 0);
    any = true;
  }
  for (const auto& [sensor, sensels] : a.sensel_masks) {
    f.add(2);
    f.add(sensor);
    for (int j : sensels) f.add(j);
    f.add(-1);
    any = true;
  }
  if (!any) return {};
  char buf[24];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(f.h));
  return buf;
}

const char* to_string(StoredResults s) {
  switch (s) {
    case StoredResults::none:
      return "none";
    case StoredResults::current:
      return "current";
    case StoredResults::stale:
      return "stale";
  }
  return "?";
}

Result<StoredResults> stored_results_state(const std::string& session_path, const std::string& method,
                                           const std::string& params_hash,
                                           const std::string& annotation_hash) {
  auto loaded = session::load_results(session_path, method, params_hash);
  if (!loaded) return loaded.error();
  if (!loaded->has_value()) return StoredResults::none;
  return (*loaded)->annotations == annotation_hash ? StoredResults::current : StoredResults::stale;
}

}  // namespace haptoscope::annotation
