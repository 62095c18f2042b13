// The viewer's recent-files store (widgets/recent_files.hpp): round trip through the JSON file, newest
// first without duplicates and at most kMaxRecentFiles, a missing file is an empty list, and a corrupt
// or foreign file is a clear error naming the file and the field - never a crash; the store keeps the
// bad file aside and starts a fresh list.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "widgets/recent_files.hpp"

namespace haptoscope::widgets {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  const fs::path d =
      fs::temp_directory_path() / ("haptoscope_recent_" + std::to_string(::getpid()) + "_" +
                                   ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(RecentFiles, SaveThenLoadGivesTheSameListNewestFirst) {
  const fs::path d = scratch();
  RecentFiles r;
  r.add(RecentKind::session, (d / "a.hsession").string());
  r.add(RecentKind::database, (d / "objects.hdb").string());
  r.add(RecentKind::session, (d / "b.hsession").string());
  ASSERT_TRUE(save_recent_files(r, (d / "recent.json").string()));
  auto loaded = load_recent_files((d / "recent.json").string());
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->files, r.files);
  ASSERT_EQ(loaded->files.size(), 3u);
  EXPECT_EQ(loaded->files[0].path, (d / "b.hsession").string());
  EXPECT_EQ(loaded->of_kind(RecentKind::session),
            (std::vector<std::string>{(d / "b.hsession").string(), (d / "a.hsession").string()}));
  EXPECT_EQ(loaded->of_kind(RecentKind::database), (std::vector<std::string>{(d / "objects.hdb").string()}));
  EXPECT_FALSE(fs::exists(d / "recent.json.tmp")) << "the temporary file is renamed over the list";
  fs::remove_all(d);
}

TEST(RecentFiles, ReopeningMovesAFileToTheFrontAndTheListIsBounded) {
  RecentFiles r;
  for (std::size_t i = 0; i < kMaxRecentFiles + 5; ++i)
    r.add(RecentKind::session, "/s/" + std::to_string(i) + ".hsession");
  ASSERT_EQ(r.files.size(), kMaxRecentFiles);
  EXPECT_EQ(r.files.front().path, "/s/" + std::to_string(kMaxRecentFiles + 4) + ".hsession");
  EXPECT_EQ(r.files.back().path, "/s/5.hsession") << "the oldest ones are dropped";
  r.add(RecentKind::session, "/s/9.hsession");
  EXPECT_EQ(r.files.size(), kMaxRecentFiles);
  EXPECT_EQ(r.files.front().path, "/s/9.hsession");
  EXPECT_EQ(std::count(r.files.begin(), r.files.end(), RecentFile{RecentKind::session, "/s/9.hsession"}), 1);
  r.add(RecentKind::database, "/s/9.hsession");  // the same path as another kind is another entry
  EXPECT_EQ(r.files.size(), kMaxRecentFiles);
  r.remove(RecentKind::database, "/s/9.hsession");
  EXPECT_EQ(r.files.front().path, "/s/9.hsession");
  EXPECT_EQ(r.files.front().kind, RecentKind::session);
}

TEST(RecentFiles, RelativePathsAreStoredAbsolute) {
  RecentFiles r;
  r.add(RecentKind::session, "some/dir/../x.hsession");
  ASSERT_EQ(r.files.size(), 1u);
  EXPECT_TRUE(fs::path(r.files[0].path).is_absolute());
  EXPECT_EQ(fs::path(r.files[0].path), (fs::current_path() / "some/x.hsession").lexically_normal());
}

TEST(RecentFiles, AMissingFileIsAnEmptyList) {
  const fs::path d = scratch();
  auto loaded = load_recent_files((d / "none.json").string());
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_TRUE(loaded->files.empty());
  fs::remove_all(d);
}

TEST(RecentFiles, CorruptOrForeignFilesAreErrorsNamingTheFileAndField) {
  const fs::path d = scratch();
  const std::string p = (d / "recent.json").string();
  struct Case {
    const char* text;
    const char* expected;  // in the message
  };
  const Case cases[] = {
      {"{\"format\": \"haptoscope.recent.v1\", \"files\": [", "not valid JSON"},
      {"\x00\x01garbage", "not valid JSON"},
      {"[1, 2]", "expected a JSON object"},
      {"{\"format\": \"something.else\", \"files\": []}", "format"},
      {"{\"format\": \"haptoscope.recent.v1\"}", "files"},
      {"{\"format\": \"haptoscope.recent.v1\", \"files\": [{\"kind\": \"movie\", \"path\": \"/a\"}]}",
       "files[0].kind"},
      {"{\"format\": \"haptoscope.recent.v1\", \"files\": [{\"kind\": \"session\", \"path\": \"/a\"}, "
       "{\"kind\": \"session\", \"path\": 7}]}",
       "files[1].path"},
      {"{\"format\": \"haptoscope.recent.v1\", \"files\": [\"/a.hsession\"]}", "files[0]"},
  };
  for (const Case& c : cases) {
    write(p, c.text);
    auto loaded = load_recent_files(p);
    ASSERT_FALSE(loaded) << c.text;
    EXPECT_NE(loaded.error().message.find(p), std::string::npos) << loaded.error().message;
    EXPECT_NE(loaded.error().message.find(c.expected), std::string::npos) << loaded.error().message;
  }
  fs::remove_all(d);
}

TEST(RecentFilesStore, ACorruptFileIsKeptAsideAndANewListStarts) {
  const fs::path d = scratch();
  const std::string p = (d / "recent.json").string();
  write(p, "not json at all");
  RecentFilesStore store;
  Status s = store.load(p);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("not valid JSON"), std::string::npos) << s.error().message;
  EXPECT_TRUE(store.list.files.empty());
  ASSERT_TRUE(fs::exists(p + ".bad")) << "the bad file is kept for the user";
  std::ifstream bad(p + ".bad");
  std::string text;
  std::getline(bad, text);
  EXPECT_EQ(text, "not json at all");

  ASSERT_TRUE(store.note_opened(RecentKind::session, (d / "a.hsession").string()));
  RecentFilesStore again;
  ASSERT_TRUE(again.load(p));
  ASSERT_EQ(again.list.files.size(), 1u);
  EXPECT_EQ(again.list.files[0], (RecentFile{RecentKind::session, (d / "a.hsession").string()}));
  fs::remove_all(d);
}

TEST(RecentFilesStore, WithoutAPathNothingIsWritten) {
  RecentFilesStore store;
  ASSERT_TRUE(store.load(""));
  ASSERT_TRUE(store.note_opened(RecentKind::database, "/x/objects.hdb"));
  EXPECT_EQ(store.list.files.size(), 1u);
}

}  // namespace
}  // namespace haptoscope::widgets
