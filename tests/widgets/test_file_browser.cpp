// The open dialog's folder listing (widgets/file_browser.hpp): ".." first (not at the root), then
// folders, then the files matching the filter, each sorted; hidden entries left out; an unreadable
// or missing folder is an error naming it.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "widgets/file_browser.hpp"

namespace haptoscope::widgets {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> names(const std::vector<DirEntry>& entries) {
  std::vector<std::string> out;
  for (const DirEntry& e : entries) out.push_back(e.directory ? e.name + "/" : e.name);
  return out;
}

TEST(FileBrowser, ListsFoldersThenMatchingFilesSorted) {
  const fs::path d = fs::temp_directory_path() / ("haptoscope_browser_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d / "zeta");
  fs::create_directories(d / "alpha");
  fs::create_directories(d / ".hidden_dir");
  for (const char* f :
       {"b.hsession", "a.hsession", "objects.hdb", "notes.txt", ".c.hsession", "x.hsession.bak"})
    std::ofstream(d / f) << "x";
  auto sessions = list_directory(d, ".hsession");
  ASSERT_TRUE(sessions) << sessions.error().message;
  EXPECT_EQ(names(*sessions),
            (std::vector<std::string>{"../", "alpha/", "zeta/", "a.hsession", "b.hsession"}));
  auto dbs = list_directory(d, ".hdb");
  ASSERT_TRUE(dbs);
  EXPECT_EQ(names(*dbs), (std::vector<std::string>{"../", "alpha/", "zeta/", "objects.hdb"}));
  auto all = list_directory(d, "");
  ASSERT_TRUE(all);
  EXPECT_EQ(names(*all), (std::vector<std::string>{"../", "alpha/", "zeta/", "a.hsession", "b.hsession",
                                                   "notes.txt", "objects.hdb", "x.hsession.bak"}));
  fs::remove_all(d);
}

TEST(FileBrowser, TheRootHasNoParentEntry) {
  auto root = list_directory("/", ".hsession");
  ASSERT_TRUE(root) << root.error().message;
  ASSERT_FALSE(root->empty());
  EXPECT_NE(root->front().name, "..");
}

TEST(FileBrowser, AMissingFolderIsAnErrorNamingIt) {
  auto missing = list_directory("/nonexistent/haptoscope/folder", ".hsession");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("/nonexistent/haptoscope/folder"), std::string::npos)
      << missing.error().message;
}

TEST(FileBrowser, OpeningStartsInTheFolderOfTheGivenFile) {
  const fs::path d = fs::temp_directory_path() / ("haptoscope_browser_start_" + std::to_string(::getpid()));
  fs::create_directories(d);
  std::ofstream(d / "s.hsession") << "x";
  FileBrowser b;
  b.open("Open session", ".hsession", (d / "s.hsession").string(), {"/r/1.hsession"});
  EXPECT_EQ(b.dir, d.lexically_normal());
  EXPECT_TRUE(b.open_requested);
  EXPECT_EQ(b.recent.size(), 1u);
  b.open("Open session", ".hsession", (d / "missing" / "x.hsession").string(), {});
  EXPECT_EQ(b.dir, fs::current_path()) << "a path that does not exist falls back to the working folder";
  fs::remove_all(d);
}

}  // namespace
}  // namespace haptoscope::widgets
