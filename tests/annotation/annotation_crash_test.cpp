// Crash safety (issue 7): a child process editing annotations in a loop is killed with SIGKILL at
// random moments; afterwards the file opens with every edit the child reported committed, at most
// the one in flight besides, and annotations equal to replaying exactly the recorded edits.

#include <signal.h>
#include <sys/wait.h>

#include <random>

#include "tests/annotation/annotation_test_util.hpp"

namespace haptoscope::annotation::test {
namespace {

constexpr int kSteps = 6;

Edit numbered_edit(int i) { return set_bookmark(i % kSteps, "edit " + std::to_string(i)); }

// The child: edits until killed, writing one byte per committed edit to `ack_fd`.
[[noreturn]] void edit_forever(const std::string& path, int ack_fd) {
  auto s = AnnotationStore::open_file(path);
  if (!s.ok() || (*s)->read_only()) ::_exit(3);
  for (int i = static_cast<int>((*s)->history().size()); i < 1000000; ++i) {
    if (!(*s)->apply(numbered_edit(i)).ok()) ::_exit(4);
    const char ack = 'k';
    if (::write(ack_fd, &ack, 1) != 1) ::_exit(5);
  }
  ::_exit(0);
}

TEST(AnnotationCrash, KilledEditorLosesAtMostTheEditInFlight) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"), kSteps);
  std::mt19937 rng(20261213);
  int committed = 0;  // edits acknowledged over all rounds
  int in_flight = 0;  // edits committed by the child but killed before it acknowledged them
  for (int round = 0; round < 10; ++round) {
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(fds[0]);
      edit_forever(path, fds[1]);
    }
    ::close(fds[1]);
    const int wanted = std::uniform_int_distribution<int>(1, 25)(rng);
    int acks = 0;
    char byte = 0;
    while (acks < wanted && ::read(fds[0], &byte, 1) == 1) ++acks;
    ASSERT_EQ(acks, wanted) << "the child stopped early";
    ::usleep(std::uniform_int_distribution<unsigned>(0, 3000)(rng));  // somewhere inside the next edit
    ::kill(child, SIGKILL);
    while (::read(fds[0], &byte, 1) == 1) ++acks;  // acks written before the kill landed
    ::close(fds[0]);
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "child exit status " << status;
    committed += acks;

    auto s = session::read_session(path);
    ASSERT_TRUE(s.ok()) << "round " << round << ": " << s.error().message;
    auto store = open_store(path);
    ASSERT_TRUE(store) << "round " << round;
    ASSERT_FALSE(store->read_only()) << store->read_only_reason();  // the killed holder's lock is gone
    const int recorded = static_cast<int>(store->history().size());
    EXPECT_GE(recorded, committed) << "round " << round << ": acknowledged edits lost";
    EXPECT_LE(recorded, committed + 1) << "round " << round;
    in_flight += recorded - committed;
    committed = recorded;  // the edit in flight may have committed just before the kill
    Annotations replayed = default_annotations();
    for (int i = 0; i < recorded; ++i) apply_forward(replayed, numbered_edit(i));
    EXPECT_TRUE(same_annotations(store->annotations(), replayed)) << "round " << round;
  }
  EXPECT_GT(committed, 10);
  std::printf("crash test: %d edits committed over 10 kills, %d of them in flight when killed\n", committed,
              in_flight);
}

}  // namespace
}  // namespace haptoscope::annotation::test
