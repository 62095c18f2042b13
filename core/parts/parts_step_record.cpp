#include "core/parts/parts_step_record.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

namespace haptoscope::parts {
namespace {

using nlohmann::json;

json number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

json pose(const geometry::Pose& T) {
  json a = json::array();
  for (double v : geometry::to_row_major(T)) a.push_back(number(v));
  return a;
}

const char* kind_name(exploration::ExplorationRequest::Kind k) {
  return k == exploration::ExplorationRequest::Kind::explore_region ? "explore-region" : "go-to-point";
}

// Field readers: false with `what` naming the field and what was expected.
struct Reader {
  std::string what;
  bool fail(const std::string& field, const std::string& expected) {
    if (what.empty()) what = field + ": expected " + expected;
    return false;
  }
  bool number(const json& v, const std::string& field, double& out) {
    if (v.is_number()) {
      out = v.get<double>();
      return true;
    }
    if (v.is_string()) {
      const auto s = v.get<std::string>();
      if (s == "nan") out = std::numeric_limits<double>::quiet_NaN();
      if (s == "inf") out = std::numeric_limits<double>::infinity();
      if (s == "-inf") out = -std::numeric_limits<double>::infinity();
      if (s == "nan" || s == "inf" || s == "-inf") return true;
    }
    return fail(field, "a number");
  }
  const json* member(const json& o, const std::string& where, const char* key) {
    auto it = o.find(key);
    if (it == o.end()) {
      fail(where + key, "a value (missing)");
      return nullptr;
    }
    return &*it;
  }
  bool get(const json& o, const std::string& where, const char* key, double& out) {
    const json* v = member(o, where, key);
    return v != nullptr && number(*v, where + key, out);
  }
  bool get(const json& o, const std::string& where, const char* key, int& out) {
    const json* v = member(o, where, key);
    if (v == nullptr) return false;
    if (!v->is_number_integer()) return fail(where + key, "an integer");
    const auto x = v->get<std::int64_t>();
    if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
      return fail(where + key, "an integer in int range");
    out = static_cast<int>(x);
    return true;
  }
  bool get(const json& o, const std::string& where, const char* key, bool& out) {
    const json* v = member(o, where, key);
    if (v == nullptr) return false;
    if (!v->is_boolean()) return fail(where + key, "true or false");
    out = v->get<bool>();
    return true;
  }
  bool get(const json& o, const std::string& where, const char* key, std::string& out) {
    const json* v = member(o, where, key);
    if (v == nullptr) return false;
    if (!v->is_string()) return fail(where + key, "a string");
    out = v->get<std::string>();
    return true;
  }
  bool get(const json& o, const std::string& where, const char* key, geometry::Pose& out) {
    const json* v = member(o, where, key);
    if (v == nullptr) return false;
    if (!v->is_array() || v->size() != 16) return fail(where + key, "an array of 16 numbers");
    std::array<double, 16> m{};
    for (std::size_t i = 0; i < 16; ++i)
      if (!number((*v)[i], where + key + "[" + std::to_string(i) + "]", m[i])) return false;
    out = geometry::from_row_major(m);
    return true;
  }
  const json* array(const json& o, const std::string& where, const char* key) {
    const json* v = member(o, where, key);
    if (v == nullptr) return nullptr;
    if (!v->is_array()) {
      fail(where + key, "an array");
      return nullptr;
    }
    return v;
  }
  const json* object(const json& o, const std::string& where, const char* key) {
    const json* v = member(o, where, key);
    if (v == nullptr) return nullptr;
    if (!v->is_object()) {
      fail(where + key, "an object");
      return nullptr;
    }
    return v;
  }
};

bool parse_status(const std::string& s, RegionStatus& out) {
  for (RegionStatus st : {RegionStatus::new_region, RegionStatus::modified, RegionStatus::unchanged,
                          RegionStatus::merged, RegionStatus::deleted})
    if (s == to_string(st)) {
      out = st;
      return true;
    }
  return false;
}

}  // namespace

const RegionReport* PartsStepView::report(int region_id) const {
  for (const auto& r : out.regions)
    if (r.id == region_id && r.status != RegionStatus::deleted) return &r;
  return nullptr;
}

const PartsRegionView* PartsStepView::region(int region_id) const {
  for (const auto& r : regions)
    if (r.id == region_id) return &r;
  return nullptr;
}

std::vector<RegionMatches> fitting_input_of(const std::vector<RegionReport>& regions) {
  std::vector<RegionMatches> input;
  for (const RegionReport& r : regions)
    if (r.status != RegionStatus::deleted && !r.matches.empty()) input.push_back({r.id, r.points, r.matches});
  return input;
}

std::string parts_step_json(const PartsStepView& view) {
  const PartsStepOutput& o = view.out;
  json j;
  j["format"] = kPartsStepFormat;
  j["step"] = view.step;
  json labels = json::array();
  for (const auto& [index, label] : view.part_labels)
    labels.push_back(
        {{"part", index}, {"name", label.name}, {"object", label.object}, {"part_index", label.part_index}});
  j["parts"] = std::move(labels);
  json regions = json::array();
  for (const RegionReport& r : o.regions) {
    json matches = json::array();
    for (const PartMatch& m : r.matches)
      matches.push_back({{"part", m.part},
                         {"weight", number(m.weight)},
                         {"log_weight", number(m.log_weight)},
                         {"T_world_part", pose(m.T_world_part)}});
    regions.push_back({{"id", r.id},
                       {"status", to_string(r.status)},
                       {"points", r.points},
                       {"merged_from", r.merged_from},
                       {"merged_into", r.merged_into},
                       {"evolved", r.evolved},
                       {"overlap", number(r.exit.overlap)},
                       {"quality", number(r.exit.quality)},
                       {"recognised", r.exit.recognised},
                       {"matches", std::move(matches)}});
  }
  j["regions"] = std::move(regions);
  json objects = json::array();
  for (std::size_t i = 0; i < o.objects.size(); ++i) {
    const ObjectHypothesis& h = o.objects[i];
    json fitted = json::array();
    for (const FittedPart& p : h.parts) {
      const int region = p.region >= 0 && static_cast<std::size_t>(p.region) < o.fitting_input.size()
                             ? o.fitting_input[static_cast<std::size_t>(p.region)].region
                             : -1;
      fitted.push_back({{"region", region}, {"match", p.match}, {"errors", number(p.errors)}});
    }
    objects.push_back({{"object", i < view.object_names.size() ? view.object_names[i] : std::string()},
                       {"T_world_object", pose(h.T_world_object)},
                       {"weight", number(h.weight)},
                       {"parts", std::move(fitted)}});
  }
  j["objects"] = std::move(objects);
  if (o.request) {
    const exploration::ExplorationRequest& q = *o.request;
    j["request"] = {{"kind", kind_name(q.kind)},
                    {"region", q.region},
                    {"point", {number(q.point.x()), number(q.point.y()), number(q.point.z())}}};
  } else {
    j["request"] = nullptr;
  }
  j["times_ms"] = {{"edges", number(view.edges_ms)},
                   {"regions", number(o.times.regions_ms)},
                   {"filters", number(o.times.filters_ms)},
                   {"fitting", number(o.times.fitting_ms)},
                   {"total", number(o.times.total_ms)}};
  return j.dump();
}

Result<PartsStepView> parse_parts_step(const std::string& text, const database::Database& objects) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return Error{"detail: expected a JSON object"};
  Reader r;
  const auto error = [&r] { return Error{"detail." + r.what}; };
  std::string format;
  if (!r.get(j, "", "format", format)) return error();
  if (format != kPartsStepFormat)
    return Error{"detail.format: \"" + format + "\", expected " + kPartsStepFormat};
  PartsStepView v;
  if (!r.get(j, "", "step", v.step)) return error();
  v.out.step = v.step;

  const json* labels = r.array(j, "", "parts");
  if (labels == nullptr) return error();
  for (std::size_t i = 0; i < labels->size(); ++i) {
    const json& l = (*labels)[i];
    const std::string where = "parts[" + std::to_string(i) + "].";
    if (!l.is_object()) return Error{"detail." + where.substr(0, where.size() - 1) + ": expected an object"};
    int index = -1;
    PartLabel label;
    if (!r.get(l, where, "part", index) || !r.get(l, where, "name", label.name) ||
        !r.get(l, where, "object", label.object) || !r.get(l, where, "part_index", label.part_index))
      return error();
    if (index < 0) return Error{"detail." + where + "part: expected >= 0"};
    if (!objects.find(label.object))
      return Error{"detail." + where + "object: \"" + label.object + "\" is not in the database"};
    v.part_labels[index] = std::move(label);
  }

  const json* regions = r.array(j, "", "regions");
  if (regions == nullptr) return error();
  for (std::size_t i = 0; i < regions->size(); ++i) {
    const json& g = (*regions)[i];
    const std::string where = "regions[" + std::to_string(i) + "].";
    if (!g.is_object()) return Error{"detail.regions[" + std::to_string(i) + "]: expected an object"};
    RegionReport rep;
    std::string status;
    if (!r.get(g, where, "id", rep.id) || !r.get(g, where, "status", status) ||
        !r.get(g, where, "points", rep.points) || !r.get(g, where, "merged_into", rep.merged_into) ||
        !r.get(g, where, "evolved", rep.evolved) || !r.get(g, where, "overlap", rep.exit.overlap) ||
        !r.get(g, where, "quality", rep.exit.quality) || !r.get(g, where, "recognised", rep.exit.recognised))
      return error();
    if (!parse_status(status, rep.status))
      return Error{"detail." + where + "status: \"" + status +
                   "\", expected new, modified, unchanged, merged or deleted"};
    if (rep.points < 0) return Error{"detail." + where + "points: expected >= 0"};
    const json* from = r.array(g, where, "merged_from");
    if (from == nullptr) return error();
    for (const json& id : *from) {
      if (!id.is_number_integer()) return Error{"detail." + where + "merged_from: expected integers"};
      rep.merged_from.push_back(id.get<int>());
    }
    const json* matches = r.array(g, where, "matches");
    if (matches == nullptr) return error();
    for (std::size_t m = 0; m < matches->size(); ++m) {
      const json& mj = (*matches)[m];
      const std::string mw = where + "matches[" + std::to_string(m) + "].";
      if (!mj.is_object()) return Error{"detail." + mw.substr(0, mw.size() - 1) + ": expected an object"};
      PartMatch pm;
      if (!r.get(mj, mw, "part", pm.part) || !r.get(mj, mw, "weight", pm.weight) ||
          !r.get(mj, mw, "log_weight", pm.log_weight) || !r.get(mj, mw, "T_world_part", pm.T_world_part))
        return error();
      if (!v.part_labels.contains(pm.part))
        return Error{"detail." + mw + "part: " + std::to_string(pm.part) +
                     " is not in the step's parts table"};
      rep.matches.push_back(pm);
    }
    v.out.regions.push_back(std::move(rep));
  }
  v.out.fitting_input = fitting_input_of(v.out.regions);

  const json* hyps = r.array(j, "", "objects");
  if (hyps == nullptr) return error();
  for (std::size_t i = 0; i < hyps->size(); ++i) {
    const json& h = (*hyps)[i];
    const std::string where = "objects[" + std::to_string(i) + "].";
    if (!h.is_object()) return Error{"detail.objects[" + std::to_string(i) + "]: expected an object"};
    ObjectHypothesis oh;
    std::string name;
    if (!r.get(h, where, "object", name) || !r.get(h, where, "T_world_object", oh.T_world_object) ||
        !r.get(h, where, "weight", oh.weight))
      return error();
    const auto index = objects.find(name);
    if (!index) return Error{"detail." + where + "object: \"" + name + "\" is not in the database"};
    oh.object = static_cast<int>(*index);
    const json* fitted = r.array(h, where, "parts");
    if (fitted == nullptr) return error();
    for (std::size_t p = 0; p < fitted->size(); ++p) {
      const json& f = (*fitted)[p];
      const std::string fw = where + "parts[" + std::to_string(p) + "].";
      if (!f.is_object()) return Error{"detail." + fw.substr(0, fw.size() - 1) + ": expected an object"};
      int region = -1;
      FittedPart fp;
      if (!r.get(f, fw, "region", region) || !r.get(f, fw, "match", fp.match) ||
          !r.get(f, fw, "errors", fp.errors))
        return error();
      fp.region = -1;
      for (std::size_t k = 0; k < v.out.fitting_input.size(); ++k)
        if (v.out.fitting_input[k].region == region) fp.region = static_cast<int>(k);
      if (fp.region < 0)
        return Error{"detail." + fw + "region: " + std::to_string(region) +
                     " is no alive region with matches"};
      const auto& ms = v.out.fitting_input[static_cast<std::size_t>(fp.region)].matches;
      if (fp.match < 0 || static_cast<std::size_t>(fp.match) >= ms.size())
        return Error{"detail." + fw + "match: " + std::to_string(fp.match) + " outside region " +
                     std::to_string(region) + "'s " + std::to_string(ms.size()) + " matches"};
      oh.parts.push_back(fp);
    }
    v.out.objects.push_back(std::move(oh));
    v.object_names.push_back(std::move(name));
  }

  const json* request = r.member(j, "", "request");
  if (request == nullptr) return error();
  if (!request->is_null()) {
    if (!request->is_object()) return Error{"detail.request: expected an object or null"};
    exploration::ExplorationRequest q;
    std::string kind;
    if (!r.get(*request, "request.", "kind", kind) || !r.get(*request, "request.", "region", q.region))
      return error();
    if (kind == "explore-region")
      q.kind = exploration::ExplorationRequest::Kind::explore_region;
    else if (kind == "go-to-point")
      q.kind = exploration::ExplorationRequest::Kind::go_to_point;
    else
      return Error{"detail.request.kind: \"" + kind + "\", expected explore-region or go-to-point"};
    const json* point = r.array(*request, "request.", "point");
    if (point == nullptr) return error();
    if (point->size() != 3) return Error{"detail.request.point: expected 3 numbers"};
    for (int c = 0; c < 3; ++c)
      if (!r.number((*point)[static_cast<std::size_t>(c)], "request.point", q.point[c])) return error();
    v.out.request = q;
  }

  const json* times = r.object(j, "", "times_ms");
  if (times == nullptr) return error();
  if (!r.get(*times, "times_ms.", "edges", v.edges_ms) ||
      !r.get(*times, "times_ms.", "regions", v.out.times.regions_ms) ||
      !r.get(*times, "times_ms.", "filters", v.out.times.filters_ms) ||
      !r.get(*times, "times_ms.", "fitting", v.out.times.fitting_ms) ||
      !r.get(*times, "times_ms.", "total", v.out.times.total_ms))
    return error();
  return v;
}

}  // namespace haptoscope::parts
