// Crash safety: a writer killed with SIGKILL mid-recording leaves a file holding every step it
// reported as committed (one transaction per append_step, WAL, synchronous=FULL).

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "tests/session/session_test_util.hpp"

namespace haptoscope::session::test {
namespace {

using CrashSafety = SessionTest;

// Child: append steps forever, reporting each committed count on the pipe. Never returns.
[[noreturn]] void write_until_killed(const std::string& path, int fd) {
  const auto sensors = make_layouts(6, 27, 12);
  auto writer = SessionWriter::create(path, make_metadata(), sensors, "mug", "m.obj", false);
  if (!writer.ok()) _exit(2);
  for (int k = 0; k < 100000; ++k) {
    if (!(*writer)->append_step(make_step(k, sensors, 3000), make_object_pose(k)).ok()) _exit(3);
    const std::uint32_t committed = static_cast<std::uint32_t>(k + 1);
    if (write(fd, &committed, sizeof(committed)) != static_cast<ssize_t>(sizeof(committed))) _exit(4);
  }
  _exit(0);
}

TEST_F(CrashSafety, SigkillMidWriteKeepsCommittedSteps) {
  for (int trial = 0; trial < 3; ++trial) {
    const std::string path = file("crash" + std::to_string(trial) + ".hsession");
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      close(fds[0]);
      write_until_killed(path, fds[1]);
    }
    close(fds[1]);
    std::uint32_t committed = 0;
    while (committed < 5u + static_cast<std::uint32_t>(trial)) {
      ASSERT_EQ(read(fds[0], &committed, sizeof(committed)), static_cast<ssize_t>(sizeof(committed)));
    }
    // Land the kill at different points of the next transaction.
    std::this_thread::sleep_for(std::chrono::microseconds(300 * trial));
    ASSERT_EQ(kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "child exited with " << WEXITSTATUS(status);
    // Reports that arrived after the one we stopped at are committed too.
    std::uint32_t more = 0;
    while (read(fds[0], &more, sizeof(more)) == static_cast<ssize_t>(sizeof(more))) committed = more;
    close(fds[0]);

    auto r = read_session(path);
    ASSERT_TRUE(r.ok()) << r.error().message;
    ASSERT_GE(r->steps.size(), committed) << "trial " << trial;
    ASSERT_LE(r->steps.size(), committed + 1u) << "trial " << trial;  // at most the one in flight
    const auto sensors = make_layouts(6, 27, 12);
    for (std::size_t k = 0; k < r->steps.size(); ++k)
      EXPECT_TRUE(steps_equal(r->steps[k], make_step(static_cast<int>(k), sensors, 3000))) << "step " << k;
    ASSERT_EQ(r->ground_truth.T_world_object.size(), r->steps.size());
  }
}

}  // namespace
}  // namespace haptoscope::session::test
