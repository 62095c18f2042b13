#include "core/engine/worker_priority.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace haptoscope::engine {

Status set_current_thread_nice(int nice) {
  if (nice < 0 || nice > 19)
    return make_error("", "worker_nice", "nice " + std::to_string(nice) + " is outside 0..19");
  if (setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), nice) != 0)
    return make_error("", "worker_nice",
                      "setpriority(nice " + std::to_string(nice) + ") failed: " + std::strerror(errno));
  return ok_status();
}

int current_thread_nice() {
  errno = 0;
  return getpriority(PRIO_PROCESS, static_cast<id_t>(gettid()));
}

}  // namespace haptoscope::engine
