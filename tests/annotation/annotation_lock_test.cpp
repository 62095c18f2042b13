// The same session opened twice for annotation: the second opens read-only with a message naming the
// holder, refuses edits, follows the first editor's edits on reload; nothing is corrupted.

#include <sys/wait.h>

#include "tests/annotation/annotation_test_util.hpp"

namespace haptoscope::annotation::test {
namespace {

TEST(AnnotationLock, SecondOpenInTheSameProcessIsReadOnly) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  auto first = open_store(path);
  ASSERT_TRUE(first);
  ASSERT_FALSE(first->read_only()) << first->read_only_reason();
  auto second = open_store(path);
  ASSERT_TRUE(second);
  EXPECT_TRUE(second->read_only());
  EXPECT_NE(second->read_only_reason().find("is being annotated by pid " + std::to_string(::getpid())),
            std::string::npos)
      << second->read_only_reason();
  Status refused = second->apply(set_step_label(0, std::string("slip")));
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("annotations are read-only"), std::string::npos);
  EXPECT_FALSE(second->undo().ok());

  expect_ok(first->apply(set_step_label(0, std::string("slip"))));
  expect_ok(second->reload());
  EXPECT_EQ(second->annotations().step_labels.at(0), "slip");
  first.reset();
  EXPECT_FALSE(fs::exists(path + "-annotating"));  // the sidecar goes with the editor
  auto third = open_store(path);
  EXPECT_FALSE(third->read_only()) << third->read_only_reason();
}

TEST(AnnotationLock, SecondOpenFromAnotherProcessIsReadOnlyAndNothingIsCorrupted) {
  TempDir dir;
  const std::string path = write_session(dir.file("s.hsession"));
  int ready[2], go[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(go), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {  // the first editor
    ::close(ready[0]);
    ::close(go[1]);
    auto s = AnnotationStore::open_file(path);
    if (!s.ok() || (*s)->read_only()) ::_exit(3);
    char c = 'r';
    if (::write(ready[1], &c, 1) != 1) ::_exit(4);
    if (::read(go[0], &c, 1) != 1) ::_exit(5);
    if (!(*s)->apply(set_note(-1, std::string("from the child"))).ok()) ::_exit(6);
    if (::write(ready[1], &c, 1) != 1) ::_exit(7);
    if (::read(go[0], &c, 1) != 1) ::_exit(8);
    s->reset();
    ::_exit(0);
  }
  ::close(ready[1]);  // so that a child that died is seen as end of file, not waited for
  ::close(go[0]);
  char c = 0;
  const auto child_status = [&] {
    int status = 0;
    ::waitpid(child, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -status;
  };
  ASSERT_EQ(::read(ready[0], &c, 1), 1) << "the child failed with " << child_status();
  {
    auto second = open_store(path);
    ASSERT_TRUE(second);
    EXPECT_TRUE(second->read_only());
    EXPECT_NE(second->read_only_reason().find("is being annotated by pid " + std::to_string(child)),
              std::string::npos)
        << second->read_only_reason();
    EXPECT_FALSE(second->apply(set_note(-1, std::string("from the parent"))).ok());
    ASSERT_EQ(::write(go[1], &c, 1), 1);  // the child edits while we have the file open
    ASSERT_EQ(::read(ready[0], &c, 1), 1) << "the child failed with " << child_status();
    expect_ok(second->reload());
    EXPECT_EQ(second->annotations().notes.at(-1), "from the child");
  }
  ASSERT_EQ(::write(go[1], &c, 1), 1);
  ASSERT_EQ(child_status(), 0);
  ::close(ready[0]);
  ::close(go[1]);

  auto s = session::read_session(path);
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(raw_text(path, "PRAGMA integrity_check"), "ok");
  auto store = open_store(path);
  ASSERT_FALSE(store->read_only());
  EXPECT_EQ(store->annotations().notes.at(-1), "from the child");
  EXPECT_EQ(store->history().size(), 1u);
}

}  // namespace
}  // namespace haptoscope::annotation::test
