// haptoscope annotate SESSION ...: the session's annotations from scripts (docs/annotations.md). Every
// editing flag is one edit: one transaction and one entry of the undo history the viewer shares.

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "app/cli_args.hpp"
#include "app/commands.hpp"
#include "core/annotation/annotated_session.hpp"
#include "core/annotation/annotation_json.hpp"
#include "core/annotation/annotation_store.hpp"
#include "core/engine/engine.hpp"
#include "core/mapping/step_contacts.hpp"
#include "core/recognition/recognition_params.hpp"
#include "core/recognition/recognizer.hpp"
#include "core/session/results_store.hpp"
#include "core/session/session_store.hpp"

namespace haptoscope::app {
namespace {

using annotation::Annotations;
using annotation::AnnotationStore;
using annotation::Edit;
using annotation::LabelKind;

const std::vector<FlagSpec> kFlags = {
    {"list", false, "print the annotations (the default when nothing else is asked)"},
    {"json", false, "with --list: print them as JSON (the --export format)"},
    {"export", true, "FILE.json: write the annotations as JSON (sessions/FORMAT.md)"},
    {"import", true, "FILE.json: set every annotation the file lists (one edit)"},
    {"replace", false, "with --import: remove every annotation the file does not list"},
    {"define-label", true, "step|image:NAME[=DESCRIPTION]: add a label to the session's label set"},
    {"label-step", true, "K=LABEL or A-B=LABEL: label step K (or steps A..B), e.g. 3=invalid (repeatable)"},
    {"clear-step-label", true, "K or A-B: remove the label of step K (or steps A..B)"},
    {"label-image", true, "K:SENSOR=LABEL: label the Tactile Image of SENSOR at step K (repeatable)"},
    {"invalid-below", true,
     "N: label every step with fewer than N contact points invalid (contact points as the engine computes "
     "them: sensor model with the run parameters, masks applied)"},
    {"gt-object", true, "NAME: the ground-truth object (database name)"},
    {"gt-pose", true, "K=x,y,z,rx,ry,rz: the object's ground-truth pose at step K (m, rad)"},
    {"propagate", false, "with --gt-pose / --accept-hypothesis: also for every later step (static object)"},
    {"accept-hypothesis", true,
     "K:RANK: the stored result's hypothesis RANK (1 = top-1) at step K becomes the ground truth "
     "(results of --method and the run parameters)"},
    {"copy-gt-from", true,
     "OTHER.hsession: copy the ground truth (annotated, else recorded) of another session with as many "
     "steps"},
    {"mask", true, "SENSOR=J,J,A-B or SENSOR=all: mark sensels of a pad dead (j = row * cols + col)"},
    {"unmask", true, "SENSOR: remove the pad's mask"},
    {"note", true, "TEXT: the session's note (empty text removes it)"},
    {"step-note", true, "K=TEXT: the note of step K (empty text removes it)"},
    {"bookmark", true, "K=NAME: bookmark step K on the timeline (empty name removes it)"},
    {"undo", false, "undo the last edit (repeatable; also the viewer's edits)"},
    {"redo", false, "redo the last undone edit (repeatable)"},
    {"history", false, "print the edit history (undo stack, then redo stack)"},
    {"stale", false, "print whether the results stored for --method and the run parameters are stale"},
    {"method", true, "batch-ransac|batch-ransac-icp|bricpsf|bricpsf-movable (default: as haptoscope run)"},
    {"params", true, "FILE.json: run parameters (for --invalid-below, --accept-hypothesis, --stale)"},
    {"set", true, "name=value: override one run parameter (repeatable)"},
    {"help", false, "this text"},
};

constexpr const char* kSynopsis =
    "haptoscope annotate SESSION [--list [--json]] [--export FILE] [--import FILE [--replace]]\n"
    "         [--label-step K=LABEL]... [--invalid-below N] [--gt-object NAME] [--gt-pose K=x,y,z,rx,ry,rz "
    "[--propagate]]\n"
    "         [--accept-hypothesis K:RANK] [--copy-gt-from OTHER] [--mask SENSOR=J,...] [--note TEXT]\n"
    "         [--step-note K=TEXT] [--bookmark K=NAME] [--undo]... [--redo]... [--history] [--stale]";

constexpr const char* kNotes =
    "\nEach editing flag is one edit (one transaction, one undo step), applied in this order: import,\n"
    "define-label, gt-object, gt-pose, accept-hypothesis, copy-gt-from, label-step, clear-step-label,\n"
    "label-image, mask, unmask, invalid-below, note, step-note, bookmark; then undo/redo (not together\n"
    "with edits); then export, list, history, stale. A session another process is annotating opens\n"
    "read-only: listing works, edits fail with a message naming that process.\n";

Result<int> integer_in(const std::string& text, const std::string& flag, long long lo, long long hi) {
  auto v = parse_integer(text, flag);
  if (!v) return v.error();
  if (*v < lo || *v > hi)
    return Error{"--" + flag + ": expected " + std::to_string(lo) + " ... " + std::to_string(hi) + ", got " +
                 text};
  return static_cast<int>(*v);
}

// "K" or "A-B" -> [A, B].
Result<std::pair<int, int>> step_range(const std::string& text, const std::string& flag, int steps) {
  const std::size_t dash = text.find('-', 1);
  auto a = integer_in(text.substr(0, dash), flag, 0, steps - 1);
  if (!a) return a.error();
  if (dash == std::string::npos) return std::pair{*a, *a};
  auto b = integer_in(text.substr(dash + 1), flag, *a, steps - 1);
  if (!b) return b.error();
  return std::pair{*a, *b};
}

// "LEFT=RIGHT" split at the first '='.
Result<std::pair<std::string, std::string>> assignment(const std::string& text, const std::string& flag,
                                                       const char* form) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) return Error{"--" + flag + ": expected " + form + ", got \"" + text + "\""};
  return std::pair{text.substr(0, eq), text.substr(eq + 1)};
}

Result<std::string> read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(path, "", "cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Result<std::vector<int>> sensel_list(const std::string& text, const std::string& flag, int n) {
  std::vector<int> out;
  if (text == "all") {
    for (int j = 0; j < n; ++j) out.push_back(j);
    return out;
  }
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    auto r = step_range(item, flag, n);  // the same "J" / "A-B" form, bounded by the sensel count
    if (!r) return r.error();
    for (int j = r->first; j <= r->second; ++j) out.push_back(j);
  }
  if (out.empty()) return Error{"--" + flag + ": no sensels given"};
  return out;
}

struct RunSettings {
  recognition::Method method = recognition::Method::bricpsf;
  recognition::RecognitionParams params;
};

Result<RunSettings> run_settings(const ParsedArgs& a, const session::Session& s) {
  RunSettings r;
  r.method = engine::default_method(s.metadata);
  if (auto m = a.get("method"))
    if (!recognition::parse_method(*m, r.method))
      return Error{"--method: expected batch-ransac, batch-ransac-icp, bricpsf or bricpsf-movable, got \"" +
                   *m + "\""};
  if (r.method == recognition::Method::parts)
    return Error{"--method parts: recognition by parts runs in `haptoscope run` and the viewer only"};
  if (auto file = a.get("params")) {
    auto loaded = recognition::load_params(*file);
    if (!loaded) return loaded.error();
    r.params = *loaded;
  }
  if (a.has("set"))
    for (const std::string& assignment_text : a.flags.at("set"))
      if (Status st = recognition::set_param(r.params, assignment_text); !st)
        return Error{"--set: " + st.error().message};
  if (Status st = recognition::validate(r.params); !st) return st.error();
  r.params =
      engine::effective_params(r.params, r.method, s.metadata);  // the engine's key (session_params.hpp)
  return r;
}

void print_annotations(const Annotations& a, const session::Session& s) {
  std::printf("session %s: %zu steps\n", s.path.c_str(), s.steps.size());
  std::printf("labels:");
  for (const auto& [key, def] : a.labels)
    std::printf(" %s:%s%s", annotation::to_string(key.first), key.second.c_str(), def.builtin ? "" : "*");
  std::printf("   (* custom)\n");
  if (a.ground_truth_object)
    std::printf("ground truth: %s, %zu annotated poses\n", a.ground_truth_object->c_str(),
                a.ground_truth_poses.size());
  for (const auto& [step, label] : a.step_labels) std::printf("step %d: %s\n", step, label.c_str());
  for (const auto& [key, label] : a.image_labels)
    std::printf("step %d, sensor %d: %s\n", key.first, key.second, label.c_str());
  for (const auto& [sensor, sensels] : a.sensel_masks)
    std::printf("sensor %d: %zu masked sensels\n", sensor, sensels.size());
  for (const auto& [step, text] : a.notes)
    std::printf("note %s: %s\n", step < 0 ? "session" : ("step " + std::to_string(step)).c_str(),
                text.c_str());
  for (const auto& [step, name] : a.bookmarks) std::printf("bookmark step %d: %s\n", step, name.c_str());
}

// The ground truth (object, one pose per step) of another session: annotated if complete, else recorded.
Result<Edit> copy_ground_truth(const std::string& other_path, const session::Session& target) {
  auto other = session::read_session(other_path);
  if (!other) return other.error();
  auto ann = annotation::read_annotations(*other);
  if (!ann) return ann.error();
  const session::Session effective = annotation::annotated_session(*other, *ann);
  if (!effective.has_ground_truth)
    return make_error(other_path, "", "has no ground truth (recorded or annotated for every step) to copy");
  if (effective.steps.size() != target.steps.size())
    return make_error(other_path, "",
                      std::to_string(effective.steps.size()) + " steps, but " + target.path + " has " +
                          std::to_string(target.steps.size()) +
                          ": ground truth is per step, so both need as many");
  Edit e{"copy ground truth from " + other_path, {}};
  annotation::Edit object = annotation::set_ground_truth(effective.ground_truth.object, 0,
                                                         effective.ground_truth.T_world_object[0], false, 0);
  e.changes = object.changes;
  for (std::size_t k = 1; k < effective.steps.size(); ++k) {
    annotation::Edit pose = annotation::set_ground_truth(std::nullopt, static_cast<int>(k),
                                                         effective.ground_truth.T_world_object[k], false, 0);
    e.changes.insert(e.changes.end(), pose.changes.begin(), pose.changes.end());
  }
  return e;
}

// Edits from the command line, in the documented order.
Result<std::vector<Edit>> edits_from(const ParsedArgs& a, const session::Session& s, AnnotationStore& store) {
  std::vector<Edit> edits;
  const int steps = static_cast<int>(s.steps.size());
  const auto values = [&](const char* name) {
    return a.has(name) ? a.flags.at(name) : std::vector<std::string>{};
  };
  if (auto file = a.get("import")) {
    auto text = read_file(*file);
    if (!text) return text.error();
    auto imported =
        annotation::import_annotations(store.annotations(), *text, *file, store.shape(), a.has("replace"));
    if (!imported) return imported.error();
    edits.push_back(annotation::diff(store.annotations(), *imported, "import " + *file));
  }
  for (const std::string& v : values("define-label")) {
    const std::size_t colon = v.find(':');
    const std::string kind = v.substr(0, colon);
    if (colon == std::string::npos || (kind != "step" && kind != "image"))
      return Error{"--define-label: expected step:NAME or image:NAME[=DESCRIPTION], got \"" + v + "\""};
    std::string name = v.substr(colon + 1), description;
    if (auto eq = name.find('='); eq != std::string::npos) {
      description = name.substr(eq + 1);
      name.resize(eq);
    }
    if (std::string bad = annotation::check_label_name(name); !bad.empty())
      return Error{"--define-label: " + bad};
    edits.push_back(
        annotation::define_label(kind == "step" ? LabelKind::step : LabelKind::image, name, description));
  }
  const std::optional<std::string> object = a.get("gt-object");
  bool object_used = false;
  for (const std::string& v : values("gt-pose")) {
    auto kv = assignment(v, "gt-pose", "K=x,y,z,rx,ry,rz");
    if (!kv) return kv.error();
    auto k = integer_in(kv->first, "gt-pose", 0, steps - 1);
    if (!k) return k.error();
    auto p = parse_double_list(kv->second, "gt-pose");
    if (!p) return p.error();
    if (p->size() != 6)
      return Error{"--gt-pose: expected 6 numbers x,y,z,rx,ry,rz, got " + std::to_string(p->size())};
    const auto& q = *p;
    edits.push_back(annotation::set_ground_truth(
        object, *k, geometry::pose_from_xyz_rpy(q[0], q[1], q[2], q[3], q[4], q[5]), a.has("propagate"),
        steps));
    object_used = object_used || object.has_value();
  }
  if (object && !object_used) {
    edits.push_back(annotation::set_ground_truth_object(object));
  }
  if (auto v = a.get("accept-hypothesis")) {
    const std::size_t colon = v->find(':');
    if (colon == std::string::npos) return Error{"--accept-hypothesis: expected K:RANK, got \"" + *v + "\""};
    auto k = integer_in(v->substr(0, colon), "accept-hypothesis", 0, steps - 1);
    if (!k) return k.error();
    auto rank = integer_in(v->substr(colon + 1), "accept-hypothesis", 1, 100000);
    if (!rank) return rank.error();
    auto settings = run_settings(a, s);
    if (!settings) return settings.error();
    const std::string method = recognition::to_string(settings->method);
    const std::string hash = recognition::params_hash(settings->params);
    auto run = session::load_results(s.path, method, hash);
    if (!run) return run.error();
    if (!run->has_value())
      return make_error(
          s.path, "results",
          "no stored run of " + method + " with params hash " + hash + " (run haptoscope run first)");
    const session::StoredStep& st = (**run).steps.at(static_cast<std::size_t>(*k));
    if (*rank > static_cast<int>(st.hypotheses.size()))
      return make_error(s.path, "results, step " + std::to_string(*k),
                        "hypothesis rank " + std::to_string(*rank) + ": the step has " +
                            std::to_string(st.hypotheses.size()) + " hypotheses");
    const session::StoredHypothesis& h = st.hypotheses[static_cast<std::size_t>(*rank - 1)];
    edits.push_back(annotation::accept_hypothesis(
        *k, *rank, h.object, geometry::from_row_major(h.T_world_object), a.has("propagate"), steps));
  }
  if (auto other = a.get("copy-gt-from")) {
    auto e = copy_ground_truth(*other, s);
    if (!e) return e.error();
    edits.push_back(std::move(*e));
  }
  for (const std::string& v : values("label-step")) {
    auto kv = assignment(v, "label-step", "K=LABEL or A-B=LABEL");
    if (!kv) return kv.error();
    auto r = step_range(kv->first, "label-step", steps);
    if (!r) return r.error();
    Edit e{"label step" +
               (r->first == r->second ? " " + std::to_string(r->first)
                                      : "s " + std::to_string(r->first) + "-" + std::to_string(r->second)) +
               " " + kv->second,
           {}};
    for (int k = r->first; k <= r->second; ++k)
      e.changes.push_back(annotation::set_step_label(k, kv->second).changes[0]);
    edits.push_back(std::move(e));
  }
  for (const std::string& v : values("clear-step-label")) {
    auto r = step_range(v, "clear-step-label", steps);
    if (!r) return r.error();
    Edit e{"clear label of step(s) " + v, {}};
    for (int k = r->first; k <= r->second; ++k)
      e.changes.push_back(annotation::set_step_label(k, std::nullopt).changes[0]);
    edits.push_back(std::move(e));
  }
  for (const std::string& v : values("label-image")) {
    auto kv = assignment(v, "label-image", "K:SENSOR=LABEL");
    if (!kv) return kv.error();
    const std::size_t colon = kv->first.find(':');
    if (colon == std::string::npos) return Error{"--label-image: expected K:SENSOR=LABEL, got \"" + v + "\""};
    auto k = integer_in(kv->first.substr(0, colon), "label-image", 0, steps - 1);
    if (!k) return k.error();
    auto sensor = integer_in(kv->first.substr(colon + 1), "label-image", 0, 1 << 30);
    if (!sensor) return sensor.error();
    edits.push_back(annotation::set_image_label(*k, *sensor, kv->second));
  }
  for (const std::string& v : values("mask")) {
    auto kv = assignment(v, "mask", "SENSOR=J,J,A-B or SENSOR=all");
    if (!kv) return kv.error();
    auto sensor = integer_in(kv->first, "mask", 0, 1 << 30);
    if (!sensor) return sensor.error();
    auto it = store.shape().sensels.find(*sensor);
    if (it == store.shape().sensels.end())
      return Error{"--mask: sensor " + std::to_string(*sensor) + " is not a sensor of " + s.path};
    auto list = sensel_list(kv->second, "mask", it->second);
    if (!list) return list.error();
    edits.push_back(annotation::set_sensel_mask(*sensor, *list));
  }
  for (const std::string& v : values("unmask")) {
    auto sensor = integer_in(v, "unmask", 0, 1 << 30);
    if (!sensor) return sensor.error();
    edits.push_back(annotation::set_sensel_mask(*sensor, {}));
  }
  if (auto v = a.get("invalid-below")) {
    auto n = integer_in(*v, "invalid-below", 1, 100000000);
    if (!n) return n.error();
    auto settings = run_settings(a, s);
    if (!settings) return settings.error();
    // Counted on the session as the engine sees it, with the masks of the edits before this one.
    Annotations masks = store.annotations();
    for (const Edit& e : edits) annotation::apply_forward(masks, e);
    const session::Session seen = annotation::annotated_session(s, masks);
    const mapping::MappingParams mp = engine::mapping_params_for(settings->params);
    Edit e{"label steps with fewer than " + *v + " contact points invalid", {}};
    for (const session::Step& step : seen.steps) {
      const std::size_t points = mapping::step_contact_points(step, seen.sensors, mp).size();
      if (points < static_cast<std::size_t>(*n))
        e.changes.push_back(annotation::set_step_label(step.index, annotation::kLabelInvalid).changes[0]);
    }
    edits.push_back(std::move(e));
  }
  if (auto v = a.get("note"))
    edits.push_back(annotation::set_note(-1, v->empty() ? std::nullopt : std::optional(*v)));
  for (const std::string& v : values("step-note")) {
    auto kv = assignment(v, "step-note", "K=TEXT");
    if (!kv) return kv.error();
    auto k = integer_in(kv->first, "step-note", 0, steps - 1);
    if (!k) return k.error();
    edits.push_back(annotation::set_note(*k, kv->second.empty() ? std::nullopt : std::optional(kv->second)));
  }
  for (const std::string& v : values("bookmark")) {
    auto kv = assignment(v, "bookmark", "K=NAME");
    if (!kv) return kv.error();
    auto k = integer_in(kv->first, "bookmark", 0, steps - 1);
    if (!k) return k.error();
    edits.push_back(
        annotation::set_bookmark(*k, kv->second.empty() ? std::nullopt : std::optional(kv->second)));
  }
  return edits;
}

int fail(const std::string& message, int code = 1) {
  std::fprintf(stderr, "haptoscope: %s\n", message.c_str());
  return code;
}

}  // namespace

int run_annotate(const std::vector<std::string>& args) {
  auto parsed = parse_args(args, kFlags, "annotate");
  if (!parsed) return fail(parsed.error().message, 2);
  const ParsedArgs& a = *parsed;
  if (a.has("help")) {
    std::printf("%s%s", usage_of(kSynopsis, kFlags).c_str(), kNotes);
    return 0;
  }
  if (a.positional.size() != 1)
    return fail(a.positional.empty() ? "annotate: give one SESSION file (see: haptoscope annotate --help)"
                                     : "annotate: unexpected argument \"" + a.positional[1] + "\"",
                2);
  auto s = session::read_session(a.positional[0]);
  if (!s) return fail(s.error().message, 2);
  const bool undoing = a.has("undo") || a.has("redo");
  const bool editing_flags = a.has("import") || a.has("define-label") || a.has("label-step") ||
                             a.has("clear-step-label") || a.has("label-image") || a.has("invalid-below") ||
                             a.has("gt-object") || a.has("gt-pose") || a.has("accept-hypothesis") ||
                             a.has("copy-gt-from") || a.has("mask") || a.has("unmask") || a.has("note") ||
                             a.has("step-note") || a.has("bookmark");
  if (undoing && editing_flags) return fail("annotate: --undo/--redo cannot be combined with edits", 2);
  if (a.has("replace") && !a.has("import")) return fail("annotate: --replace needs --import FILE", 2);
  if (a.has("propagate") && !a.has("gt-pose") && !a.has("accept-hypothesis"))
    return fail("annotate: --propagate needs --gt-pose or --accept-hypothesis", 2);

  annotation::OpenOptions options;
  options.read_only = !undoing && !editing_flags;
  auto store = AnnotationStore::open(*s, options);
  if (!store) return fail(store.error().message, 2);
  AnnotationStore& st = **store;
  if ((undoing || editing_flags) && st.read_only()) return fail(st.read_only_reason() + "; nothing changed");

  if (editing_flags) {
    auto edits = edits_from(a, *s, st);
    if (!edits) return fail(edits.error().message, 2);
    for (Edit& e : *edits) {
      const std::string description = e.description;
      if (Status r = st.apply(std::move(e)); !r) return fail(r.error().message);
      std::fprintf(stderr, "applied: %s\n", description.c_str());
    }
  }
  if (a.has("undo"))
    for (std::size_t i = 0; i < a.flags.at("undo").size(); ++i) {
      const std::string what = st.undo_description().value_or("");
      if (Status r = st.undo(); !r) return fail(r.error().message);
      std::fprintf(stderr, "undone: %s\n", what.c_str());
    }
  if (a.has("redo"))
    for (std::size_t i = 0; i < a.flags.at("redo").size(); ++i) {
      const std::string what = st.redo_description().value_or("");
      if (Status r = st.redo(); !r) return fail(r.error().message);
      std::fprintf(stderr, "redone: %s\n", what.c_str());
    }

  if (auto out = a.get("export")) {
    std::ofstream f(*out, std::ios::binary | std::ios::trunc);
    f << annotation::annotations_to_json(st.annotations());
    if (!f.good()) return fail(*out + ": cannot write");
  }
  const bool other_output = a.has("export") || a.has("history") || a.has("stale");
  if (a.has("list") || a.has("json") || (!editing_flags && !undoing && !other_output)) {
    if (a.has("json"))
      std::printf("%s", annotation::annotations_to_json(st.annotations()).c_str());
    else
      print_annotations(st.annotations(), *s);
  }
  if (a.has("history")) {
    for (const annotation::HistoryEntry& h : st.history())
      std::printf("%6lld  %s  %s%s\n", static_cast<long long>(h.seq), h.created_utc.c_str(),
                  h.description.c_str(), h.undone ? "  (undone: redo stack)" : "");
  }
  if (a.has("stale")) {
    auto settings = run_settings(a, *s);
    if (!settings) return fail(settings.error().message, 2);
    const std::string method = recognition::to_string(settings->method);
    const std::string hash = recognition::params_hash(settings->params);
    auto state = annotation::stored_results_state(s->path, method, hash,
                                                  annotation::results_hash(*s, st.annotations()));
    if (!state) return fail(state.error().message);
    std::printf("results %s %s: %s\n", method.c_str(), hash.c_str(), annotation::to_string(*state));
  }
  return 0;
}

}  // namespace haptoscope::app
