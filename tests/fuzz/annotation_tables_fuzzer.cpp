// libFuzzer target: arbitrary bytes as a .hsession file whose annotation tables (sessions/FORMAT.md
// "Annotations") are read by read_annotations and by a read-only AnnotationStore (the viewer's open).
// Never a crash; an error names the file; accepted annotations pass check_annotations against the
// session's shape, and both readers agree.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/annotation/annotation_edit.hpp"
#include "core/annotation/annotation_json.hpp"
#include "core/annotation/annotation_store.hpp"
#include "core/session/session_store.hpp"

namespace {

using namespace haptoscope;

const std::string& scratch_path() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/annotation_tables_fuzz_" +
           std::to_string(::getpid()) + ".hsession";
  }();
  return path;
}

void remove_scratch(const std::string& path) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal", "-annotating"})
    std::remove((path + suffix).c_str());
}

void check_error(const std::string& message, const std::string& path) {
  if (message.find(path) == std::string::npos) std::abort();  // errors name the file
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch_path();
  remove_scratch(path);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  const bool written = size == 0 || std::fwrite(data, 1, size, f) == size;
  std::fclose(f);
  if (!written) return 0;

  auto session = session::read_session(path);
  if (!session) {  // the measurements are the session reader's target; nothing to annotate here
    remove_scratch(path);
    return 0;
  }
  auto read = annotation::read_annotations(*session);
  if (!read) check_error(read.error().message, path);
  if (read && annotation::check_annotations(*read, annotation::shape_of(*session))) std::abort();

  {
    annotation::OpenOptions read_only;
    read_only.read_only = true;
    auto store = annotation::AnnotationStore::open(*session, read_only);
    if (!store) {
      check_error(store.error().message, path);
    } else {
      if (!read) std::abort();  // the store accepted what read_annotations refused
      if (annotation::annotations_to_json((*store)->annotations()) != annotation::annotations_to_json(*read))
        std::abort();
    }
  }  // the store closes before the file goes
  remove_scratch(path);
  return 0;
}
