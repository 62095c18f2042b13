// libFuzzer target: arbitrary bytes as an annotation JSON file (`haptoscope annotate --import`,
// sessions/FORMAT.md "Annotation JSON") through parse_annotations_json and import_annotations (merge
// and replace) against a fixed session shape. Never a crash; every error names the file, the line and
// the column ("fuzz.json:LINE:COLUMN: ..."); an accepted import passes check_annotations and survives
// an export / import round trip unchanged.

#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/annotation/annotation_json.hpp"
#include "core/annotation/annotation_store.hpp"

namespace {

using namespace haptoscope::annotation;

const char* const kSource = "fuzz.json";

// 40 steps, pads 0..5 of 27 x 12 sensels (the largest of the example sessions, so their exported
// annotations import) with an image at every step; pad 5 has none at step 39.
const SessionShape& shape() {
  static const SessionShape s = [] {
    SessionShape out;
    out.steps = 40;
    for (int id = 0; id < 6; ++id) out.sensels[id] = 27 * 12;
    out.image_sensors.assign(40, {0, 1, 2, 3, 4, 5});
    out.image_sensors[39] = {0, 1, 2, 3, 4};
    return out;
  }();
  return s;
}

// "fuzz.json:LINE:COLUMN: " with LINE and COLUMN positive integers.
bool names_line_and_column(const std::string& message) {
  const std::string prefix = std::string(kSource) + ":";
  if (message.compare(0, prefix.size(), prefix) != 0) return false;
  std::size_t i = prefix.size();
  for (int field = 0; field < 2; ++field) {
    const std::size_t start = i;
    while (i < message.size() && std::isdigit(static_cast<unsigned char>(message[i]))) ++i;
    if (i == start || i >= message.size() || message[i] != ':') return false;
    ++i;
  }
  return true;
}

void check_error(const std::string& message) {
  if (!names_line_and_column(message)) std::abort();
}

bool same(const Annotations& a, const Annotations& b) {
  return annotations_to_json(a) == annotations_to_json(b);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto parsed = parse_annotations_json(text, kSource);
  if (!parsed) check_error(parsed.error().message);

  const Annotations current = default_annotations();
  for (bool replace : {false, true}) {
    auto imported = import_annotations(current, text, kSource, shape(), replace);
    if (!imported) {
      check_error(imported.error().message);
      continue;
    }
    if (!parsed) std::abort();  // an import of what does not parse
    if (check_annotations(*imported, shape())) std::abort();
    // Export and import again (replace): the same annotations.
    auto again = import_annotations(current, annotations_to_json(*imported), kSource, shape(), true);
    if (!again || !same(*again, *imported)) std::abort();
  }
  return 0;
}
