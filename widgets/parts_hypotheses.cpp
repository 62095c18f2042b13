#include "widgets/parts_hypotheses.hpp"

#include <imgui.h>

#include <cstdio>

namespace haptoscope::widgets {

std::string part_fitting_text(const ViewerModel& model, int step, std::size_t rank) {
  if (model.method() != recognition::Method::parts) return "";
  const auto view = model.parts_run().at(step);
  const auto parts_db = model.parts_run().part_database();
  if (!view || !parts_db || rank >= view->out.objects.size()) return "";
  const parts::ObjectHypothesis& h = view->out.objects[rank];
  char line[160];
  std::snprintf(line, sizeof line, "part fitting (Algorithms 2, 3): weight %.4g (Eq 9.2) from %zu region(s)",
                h.weight, h.parts.size());
  std::string text = line;
  for (const parts::FittedPart& p : h.parts) {
    if (p.region < 0 || static_cast<std::size_t>(p.region) >= view->out.fitting_input.size()) continue;
    const parts::RegionMatches& rm = view->out.fitting_input[static_cast<std::size_t>(p.region)];
    if (p.match < 0 || static_cast<std::size_t>(p.match) >= rm.matches.size()) continue;
    const int part = rm.matches[static_cast<std::size_t>(p.match)].part;
    const std::string name = part >= 0 && static_cast<std::size_t>(part) < parts_db->size()
                                 ? parts_db->info[static_cast<std::size_t>(part)].name
                                 : "?";
    std::snprintf(line, sizeof line, "\nregion %d (%d points): match %d, %s, Eq 9.3 factor %.2f", rm.region,
                  rm.points, p.match + 1, name.c_str(), p.errors);
    text += line;
  }
  return text;
}

std::optional<FittedFrom> fitted_from(const ViewerModel& model, int step, std::size_t rank) {
  if (model.method() != recognition::Method::parts) return std::nullopt;
  const auto view = model.parts_run().at(step);
  if (!view || rank >= view->out.objects.size()) return std::nullopt;
  FittedFrom f;
  for (const parts::FittedPart& p : view->out.objects[rank].parts) {
    ++f.parts;
    if (p.region >= 0 && static_cast<std::size_t>(p.region) < view->out.fitting_input.size())
      f.points += view->out.fitting_input[static_cast<std::size_t>(p.region)].points;
  }
  return f;
}

void describe_part_fitting(const ViewerModel& model, int step, std::size_t rank) {
  if (!ImGui::IsItemHovered()) return;
  const std::string text = part_fitting_text(model, step, rank);
  if (!text.empty()) ImGui::SetTooltip("%s", text.c_str());
}

}  // namespace haptoscope::widgets
