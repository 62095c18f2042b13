#pragma once
// The engine worker's CPU priority (issue 5 §6): the GUI thread must win the CPU over the recognition
// (2 cores here: the worker's threads would otherwise take turns with the frame). Linux per-thread
// nice: setpriority(PRIO_PROCESS, tid) changes only the calling thread, and threads it creates later
// (the recognition's parallel loops, OpenMP teams started from it) inherit the value.

#include "core/common/result.hpp"

namespace haptoscope::engine {

// The interactive viewer's worker nice (RunOptions::worker_nice): weight 110 against the GUI's 1024 (nice 0),
// so a busy GUI thread gets ~90 % of a contended core while an idle one leaves the worker all of it.
inline constexpr int kWorkerNice = 10;

// Sets the calling thread's nice value (0..19; raising it needs no privilege). The error names the
// value and errno's message.
[[nodiscard]] Status set_current_thread_nice(int nice);
// The calling thread's nice value.
[[nodiscard]] int current_thread_nice();

}  // namespace haptoscope::engine
