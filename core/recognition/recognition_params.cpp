#include "core/recognition/recognition_params.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <vector>

#include "core/common/stable_hash.hpp"

namespace haptoscope::recognition {
namespace {

using P = RecognitionParams;
constexpr double kPi = std::numbers::pi;

// clang-format off
constexpr ParamDescriptor kTable[] = {
  {"contact_threshold", &P::contact_threshold, "1", 0.0, 1.0, true, "§3.1",
   "sensel j is in contact iff e_j > contact_threshold * e_max"},
  {"sigma_sensel", &P::sigma_sensel, "m", 0.0, 0.01, false, "Eq 3.2",
   "standard deviation of the sensel contact height z_j"},
  {"voxel_leaf", &P::voxel_leaf, "m", 0.0, 0.05, true, "§3.4",
   "voxel grid leaf of the cumulative contact cloud"},
  {"s_objmax", &P::s_objmax, "m", 0.0, 2.0, true, "Eq 3.4",
   "maximum object length; the free-space box B grows by 2 s_objmax"},
  {"res_free", &P::res_free, "m", 0.0, 0.5, true, "Eq 3.4",
   "free-space cloud resolution (one point per free cube)"},
  {"normal_radius", &P::normal_radius, "m", 0.0, 0.1, true, "§4.1",
   "normal estimation radius"},
  {"feature_radius", &P::feature_radius, "m", 0.0, 0.1, true, "§4.1",
   "FPFH support radius"},
  {"tactile_image_features", &P::tactile_image_features, "bool", 0.0, 1.0, false, "Eq 9.1",
   "input features from each Tactile Image's own points (pad normal, border sensels excluded), fused into "
   "PC_cum by the running mean (§9.1), not from PC_cum; every method (docs/accuracy.md)"},
  {"tactile_normals", &P::tactile_normals, "bool", 0.0, 1.0, false, "§3",
   "query normals from the pads that touched each point (the pad normal at recording time, averaged per "
   "voxel; false: PCA on the cumulative cloud at normal_radius, flipped away from its centroid)"},
  {"patch_border_mask", &P::patch_border_mask, "bool", 0.0, 1.0, false, "§4.3",
   "points on the border of every contact patch that touched them are not triplet members (off by default: "
   "with 6 small ground patches only ~20 % of the points are interior and the rate fell, docs/accuracy.md)"},
  {"triplet_min_dist", &P::triplet_min_dist, "m", 0.0, 1.0, false, "§4.3",
   "triplet points are pairwise farther apart than this"},
  {"triplet_dist_tol", &P::triplet_dist_tol, "m", 0.0, 0.1, true, "§4.3",
   "candidate pairwise distances must match the triplet's within this"},
  {"num_triplets", &P::num_triplets, "count", 1.0, 100000.0, false, "§4.3",
   "N: triplets sampled per Batch RANSAC run"},
  {"registrations_per_triplet", &P::registrations_per_triplet, "count", 1.0, 1000000.0, false, "§4.3",
   "R: registrations per triplet (N*R hypotheses)"},
  {"pruning_neighbours", &P::pruning_neighbours, "count", 1.0, 10000000.0, false, "§4.3",
   "W: nearest database features kept per triplet feature"},
  {"d_outlier", &P::d_outlier, "m", 0.0, 1.0, true, "Eq 4.1",
   "contact points at least this far from the object count as outliers (error 1)"},
  {"registration_candidates", &P::registration_candidates, "count", 0.0, 1000000.0, false, "§4.3",
   "M: candidate registrations drawn per triplet; when M > R the R best by Eq 5.1 on prescreen_points "
   "contact points (and the free space) are the triplet's registrations (not in the thesis; <= R: R draws)"},
  {"prescreen_points", &P::prescreen_points, "count", 1.0, 100000.0, false, "§4.3",
   "contact points (evenly strided over PC_cum) of the registration prescreen (not in the thesis)"},
  {"geometric_registrations", &P::geometric_registrations, "count", 0.0, 1000000.0, false, "§4.3",
   "of the R registrations per triplet, this many from candidates chosen by geometry (every coarse point a "
   "first candidate; distances and normal point-pair angles; not in the thesis; 0: all FPFH-pruned)"},
  {"pair_normal_tolerance", &P::pair_normal_tolerance, "rad", 0.0, kPi, true, "§4.3",
   "the geometric candidates' normal point-pair angles match the input triplet's within this (not in the "
   "thesis)"},
  {"d_thresh", &P::d_thresh, "m", 0.0, 0.5, true, "Eq 5.3",
   "free-space points closer than this to the object are penalised"},
  {"lambda", &P::lambda, "1", 0.0, 100.0, false, "Eq 5.4",
   "weight of the free-space error"},
  {"use_free_space", &P::use_free_space, "bool", 0.0, 1.0, false, "Eq 5.1",
   "multiply wt_free into the weight (false: wt = wt_cont)"},
  {"num_hypotheses", &P::num_hypotheses, "count", 1.0, 100000.0, false, "§5.3",
   "np: hypotheses in the BRICPSF state"},
  {"psi", &P::psi, "1", 0.0, 1.0, false, "§5.3",
   "Psi: share of the state kept from evolved hypotheses, the rest from Batch RANSAC"},
  {"max_fresh_per_object", &P::max_fresh_per_object, "count", 0.0, 100000.0, false, "§5.3",
   "at most this many of the (1-Psi) np Batch RANSAC hypotheses admitted per step per object (0: no "
   "limit, the thesis; not in it)"},
  {"icp_max_iterations", &P::icp_max_iterations, "count", 0.0, 1000.0, false, "§5.3.1",
   "ICP iterations per hypothesis and step (a project choice, not in the thesis)"},
  {"icp_max_correspondence", &P::icp_max_correspondence, "m", 0.0, 1.0, true, "§5.3.1",
   "ICP correspondences farther apart than this are rejected"},
  {"icp_max_translation", &P::icp_max_translation, "m", 0.0, 1.0, false, "§5.3.1",
   "maximum total ICP change of the object origin (keeps a hypothesis in its neighbourhood)"},
  {"icp_max_rotation", &P::icp_max_rotation, "rad", 0.0, kPi, false, "§5.3.1",
   "maximum total ICP change of the object orientation"},
  {"icp_convergence", &P::icp_convergence, "m", 0.0, 1.0, false, "§5.3.1",
   "ICP stops when one iteration moves no contact point farther than this against the object (a project "
   "choice, not in the thesis)"},
  {"sigma_eef", &P::sigma_eef, "m", -1.0, 1.0, false, "§6",
   "per-step EEF position error (std dev per axis, METHOD.md §10) that static BRICPSF corrects for: each "
   "hypothesis is evaluated with every step's contact points moved by that step's MAP offset (0: no "
   "correction, the thesis; -1, the default: from the session, its preset's EEF error when above 3 mm, "
   "i.e. 0.01 for underwater, deep-sea and corroded sessions, else 0; not in the thesis)"},
  {"icp_max_iterations_movable", &P::icp_max_iterations_movable, "count", 0.0, 1000.0, false, "§5.5",
   "ICP iterations of the movable method's per-step motion estimate (a project choice, not in the thesis)"},
  {"num_triplets_movable", &P::num_triplets_movable, "count", 1.0, 100000.0, false, "§5.5",
   "N for movable objects"},
  {"max_motion", &P::max_motion, "m", 0.0, 1.0, false, "Eq 5.5",
   "maximum allowed object translation per step (penalty beyond twice this)"},
  {"max_motion_rotation", &P::max_motion_rotation, "rad", 0.0, kPi, false, "Eq 5.5",
   "maximum allowed object rotation per step (penalty beyond twice this)"},
  {"penalty_icp", &P::penalty_icp, "1", 0.0, 1.0, false, "Eq 5.5",
   "weight factor of a hypothesis whose motion exceeds twice the maximum motion"},
  {"penalty_pts_min", &P::penalty_pts_min, "1", 0.0, 1.0, false, "Eq 5.6",
   "penalty_pts of the hypothesis with the fewest map points"},
  {"penalty_pts_max", &P::penalty_pts_max, "1", 0.0, 1.0, false, "Eq 5.6",
   "penalty_pts of the hypothesis with the most map points"},
  {"min_valid_points", &P::min_valid_points, "count", 0.0, 100000.0, false, "§5.5",
   "a movable step is valid only with more contact points than this"},
  {"d_outlier_movable", &P::d_outlier_movable, "m", 0.0, 1.0, true, "Eq 5.5",
   "Eq 4.1 outlier distance of the movable method's contact weight (its scale against the Eq 5.5 "
   "penalties; not in the thesis)"},
  {"sigma_point_movable", &P::sigma_point_movable, "m", 0.0, 1.0, false, "§5.5",
   "std dev of a contact point's distance to the object in the movable motion estimate, weighed against the "
   "motion prior N(0, max_motion / 3) (0: the thesis's point-to-point ICP; not in the thesis)"},
  {"max_fresh_per_object_movable", &P::max_fresh_per_object_movable, "count", 0.0, 100000.0, false, "§5.5",
   "at most this many of the movable method's Batch RANSAC hypotheses per object and step, the first step's "
   "np included, so that near-copies of a few objects do not fill the state that Eq 5.6 then protects (0: no "
   "limit, the thesis; not in it)"},
  {"geometric_registrations_movable", &P::geometric_registrations_movable, "count", 0.0, 1000000.0, false,
   "§5.5",
   "geometric_registrations of the movable method's Batch RANSAC (0: all FPFH-pruned, the thesis; not in "
   "it)"},
};
// clang-format on

std::string format_number(double v) {
  if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 1e15)
    return std::to_string(static_cast<long long>(v));
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string range_text(const ParamDescriptor& d) {
  if (std::holds_alternative<bool P::*>(d.member)) return "true or false";
  std::string out(d.min_exclusive ? "(" : "[");  // appended piecewise: GCC 12 -Wrestrict misfires on "(" + s
  out.append(format_number(d.min)).append(", ").append(format_number(d.max)).append("]");
  return out;
}

bool in_range(const ParamDescriptor& d, double v) {
  if (!std::isfinite(v)) return false;
  return (d.min_exclusive ? v > d.min : v >= d.min) && v <= d.max;
}

Error range_error(const ParamDescriptor& d, const std::string& value_text) {
  return Error{"parameter '" + std::string(d.name) + "' = " + value_text + " is out of range: valid range " +
               range_text(d) + " (" + d.unit + ", " + d.equation + ")"};
}

Error type_error(const ParamDescriptor& d, const std::string& value_text, const char* expected) {
  return Error{"parameter '" + std::string(d.name) + "': '" + value_text + "' is not " + expected +
               "; valid range " + range_text(d)};
}

std::string value_text(const P& p, const ParamDescriptor& d) {
  return std::visit(
      [&](auto m) -> std::string {
        using T = std::remove_cvref_t<decltype(p.*m)>;
        if constexpr (std::is_same_v<T, bool>) {
          return p.*m ? "true" : "false";
        } else {
          return format_number(static_cast<double>(p.*m));
        }
      },
      d.member);
}

double numeric_value(const P& p, const ParamDescriptor& d) {
  return std::visit([&](auto m) { return static_cast<double>(p.*m); }, d.member);
}

Status check_one(const P& p, const ParamDescriptor& d) {
  if (std::holds_alternative<bool P::*>(d.member)) return ok_status();
  if (!in_range(d, numeric_value(p, d))) return range_error(d, value_text(p, d));
  return ok_status();
}

std::string unknown_message(const std::string& name) {
  std::string names;
  for (const auto& d : kTable) names += (names.empty() ? "" : ", ") + std::string(d.name);
  return "unknown parameter '" + name + "' (known: " + names + ")";
}

// Applies one JSON value to `p` (type and range checked).
Status apply_json(P& p, const ParamDescriptor& d, const nlohmann::json& v) {
  const std::string text = v.dump();
  if (auto* mb = std::get_if<bool P::*>(&d.member)) {
    if (!v.is_boolean()) return type_error(d, text, "a boolean");
    p.** mb = v.get<bool>();
    return ok_status();
  }
  if (auto* mi = std::get_if<int P::*>(&d.member)) {
    if (!v.is_number_integer()) return type_error(d, text, "an integer");
    const double x = v.is_number_unsigned() ? static_cast<double>(v.get<std::uint64_t>())
                                            : static_cast<double>(v.get<std::int64_t>());
    if (!in_range(d, x)) return range_error(d, text);
    p.** mi = static_cast<int>(x);
    return ok_status();
  }
  if (!v.is_number()) return type_error(d, text, "a number");
  const double x = v.get<double>();
  if (!in_range(d, x)) return range_error(d, text);
  p.*std::get<double P::*>(d.member) = x;
  return ok_status();
}

}  // namespace

std::span<const ParamDescriptor> param_descriptors() { return kTable; }

const ParamDescriptor* find_param(const std::string& name) {
  for (const auto& d : kTable) {
    if (name == d.name) return &d;
  }
  return nullptr;
}

Status validate(const RecognitionParams& params) {
  for (const auto& d : kTable) {
    if (auto s = check_one(params, d); !s) return s;
  }
  if (params.penalty_pts_min > params.penalty_pts_max) {
    return Error{"parameter 'penalty_pts_min' = " + format_number(params.penalty_pts_min) +
                 " exceeds 'penalty_pts_max' = " + format_number(params.penalty_pts_max) +
                 ": valid range [0, penalty_pts_max] (Eq 5.6)"};
  }
  return ok_status();
}

Status set_param(RecognitionParams& params, const std::string& name, const std::string& value) {
  const ParamDescriptor* d = find_param(name);
  if (d == nullptr) return Error{unknown_message(name)};
  RecognitionParams next = params;
  if (auto* mb = std::get_if<bool P::*>(&d->member)) {
    if (value == "true" || value == "1") {
      next.** mb = true;
    } else if (value == "false" || value == "0") {
      next.** mb = false;
    } else {
      return type_error(*d, value, "a boolean (true, false, 1, 0)");
    }
  } else if (auto* mi = std::get_if<int P::*>(&d->member)) {
    long long x = 0;
    const auto r = std::from_chars(value.data(), value.data() + value.size(), x);
    if (value.empty() || r.ec == std::errc::invalid_argument || r.ptr != value.data() + value.size()) {
      return type_error(*d, value, "an integer");
    }
    if (r.ec == std::errc::result_out_of_range || !in_range(*d, static_cast<double>(x))) {
      return range_error(*d, value);
    }
    next.** mi = static_cast<int>(x);
  } else {
    double x = 0.0;
    const auto r = std::from_chars(value.data(), value.data() + value.size(), x);
    if (value.empty() || r.ec == std::errc::invalid_argument || r.ptr != value.data() + value.size()) {
      return type_error(*d, value, "a number");
    }
    if (r.ec == std::errc::result_out_of_range || !in_range(*d, x)) return range_error(*d, value);
    next.*std::get<double P::*>(d->member) = x;
  }
  if (auto s = validate(next); !s) return s;
  params = next;
  return ok_status();
}

Status set_param(RecognitionParams& params, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    return Error{"--set '" + assignment + "': expected name=value"};
  }
  return set_param(params, assignment.substr(0, eq), assignment.substr(eq + 1));
}

Result<RecognitionParams> params_from_json(const std::string& text, const std::string& source) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    return make_error(source, "", std::string("invalid JSON: ") + e.what());
  }
  if (!j.is_object()) return make_error(source, "", "expected a JSON object {\"name\": value, ...}");
  RecognitionParams p;
  for (const auto& [key, value] : j.items()) {
    const ParamDescriptor* d = find_param(key);
    if (d == nullptr) return make_error(source, "", unknown_message(key));
    if (auto s = apply_json(p, *d, value); !s) return make_error(source, "", s.error().message);
  }
  if (auto s = validate(p); !s) return make_error(source, "", s.error().message);
  return p;
}

Result<RecognitionParams> load_params(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(path, "", "cannot open the parameter file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return params_from_json(ss.str(), path);
}

std::string params_to_json(const RecognitionParams& params) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& d : kTable) {
    std::visit([&](auto m) { j[d.name] = params.*m; }, d.member);
  }
  return j.dump(2) + "\n";
}

Status save_params(const RecognitionParams& params, const std::string& path) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) return make_error(path, "", "cannot write the parameter file");
  out << params_to_json(params);
  out.close();
  if (!out) return make_error(path, "", "write failed");
  return ok_status();
}

std::string canonical_params(const RecognitionParams& params) {
  std::vector<const ParamDescriptor*> sorted;
  for (const auto& d : kTable) sorted.push_back(&d);
  std::sort(sorted.begin(), sorted.end(), [](const ParamDescriptor* a, const ParamDescriptor* b) {
    return std::string(a->name) < b->name;
  });
  std::string out = "haptoscope.recognition.params.v1\n";
  for (const ParamDescriptor* d : sorted) {
    out += d->name;
    out += '=';
    std::visit(
        [&](auto m) {
          using T = std::remove_cvref_t<decltype(params.*m)>;
          if constexpr (std::is_same_v<T, double>) {
            const double v = params.*m == 0.0 ? 0.0 : params.*m;  // -0 hashes as +0
            out += hex64(std::bit_cast<std::uint64_t>(v));
          } else if constexpr (std::is_same_v<T, bool>) {
            out += params.*m ? '1' : '0';
          } else {
            out += std::to_string(params.*m);
          }
        },
        d->member);
    out += '\n';
  }
  return out;
}

std::string params_hash(const RecognitionParams& params) { return hex64(fnv1a64(canonical_params(params))); }

}  // namespace haptoscope::recognition
