// libFuzzer target: arbitrary bytes as a .hsession file through read_session and
// read_session_summary. Either must return a value or an Error, never crash or leak.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/session/session_store.hpp"

namespace {

// One scratch file per process (libFuzzer may run several processes with -jobs).
const std::string& scratch_path() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/session_reader_fuzz_" +
           std::to_string(::getpid()) + ".hsession";
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = scratch_path();
  for (const char* suffix : {"-wal", "-shm", "-journal"}) std::remove((path + suffix).c_str());
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return 0;
  const bool written = size == 0 || std::fwrite(data, 1, size, f) == size;
  std::fclose(f);
  if (!written) return 0;

  auto session = haptoscope::session::read_session(path);
  if (!session.ok() && session.error().message.empty()) std::abort();  // errors must say something
  auto summary = haptoscope::session::read_session_summary(path);
  if (session.ok() != summary.ok()) {
    // The summary skips images and free space, so it may accept what read_session refuses; the
    // reverse would be a bug.
    if (session.ok()) std::abort();
  }
  std::remove(path.c_str());
  return 0;
}
