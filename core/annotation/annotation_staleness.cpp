#include "core/annotation/annotation_staleness.hpp"

#include <set>

namespace haptoscope::annotation {

namespace {

bool valid_with(const session::Session& session, const Annotations& a, int step) {
  if (auto it = a.step_labels.find(step); it != a.step_labels.end()) {
    if (it->second == kLabelInvalid) return false;
    if (it->second == kLabelValid) return true;
  }
  return session.steps[static_cast<std::size_t>(step)].valid;
}

// "2, 3, 5-9": ascending values with runs collapsed.
std::string ranges(const std::vector<int>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size();) {
    std::size_t j = i;
    while (j + 1 < values.size() && values[j + 1] == values[j] + 1) ++j;
    if (!out.empty()) out.append(", ");
    out.append(std::to_string(values[i]));
    if (j > i) out.append("-").append(std::to_string(values[j]));
    i = j + 1;
  }
  return out;
}

}  // namespace

Staleness staleness(const session::Session& session, const Annotations& run, const Annotations& now) {
  Staleness s;
  for (int step = 0; step < static_cast<int>(session.steps.size()); ++step) {
    if (valid_with(session, run, step) != valid_with(session, now, step)) s.validity_steps.push_back(step);
    const auto a = run.ground_truth_poses.find(step), b = now.ground_truth_poses.find(step);
    const bool in_a = a != run.ground_truth_poses.end(), in_b = b != now.ground_truth_poses.end();
    if (in_a != in_b || (in_a && a->second.matrix() != b->second.matrix()))
      s.ground_truth_steps.push_back(step);
  }
  std::set<int> sensors;
  for (const auto& [id, mask] : run.sensel_masks) sensors.insert(id);
  for (const auto& [id, mask] : now.sensel_masks) sensors.insert(id);
  for (int id : sensors) {
    const auto a = run.sensel_masks.find(id), b = now.sensel_masks.find(id);
    const std::vector<int> none;
    if ((a == run.sensel_masks.end() ? none : a->second) != (b == now.sensel_masks.end() ? none : b->second))
      s.mask_sensors.push_back(id);
  }
  s.ground_truth_object = run.ground_truth_object != now.ground_truth_object;
  return s;
}

std::string Staleness::summary(const session::Session& session) const {
  std::string out;
  auto add = [&](const char* what, const std::string& detail) {
    if (!out.empty()) out.append(", ");
    out.append(what).append(" (").append(detail).append(")");
  };
  auto steps = [](const std::vector<int>& values) {
    std::string s(values.size() > 1 ? "steps " : "step ");
    return s.append(ranges(values));
  };
  if (!validity_steps.empty()) add("step validity", steps(validity_steps));
  if (!mask_sensors.empty()) {
    std::string pads;
    for (int id : mask_sensors) {
      std::string name = "sensor " + std::to_string(id);
      for (const auto& layout : session.sensors)
        if (layout.id == id) name = layout.name;
      if (!pads.empty()) pads.append(", ");
      pads.append(name);
    }
    add("masks", pads);
  }
  if (ground_truth_object || !ground_truth_steps.empty()) {
    std::string what = ground_truth_object ? "object" : "";
    if (!ground_truth_steps.empty()) {
      if (!what.empty()) what.append("; ");
      what.append(steps(ground_truth_steps));
    }
    add("ground truth", what);
  }
  return out;
}

}  // namespace haptoscope::annotation
