#pragma once
// The viewer's recent files (File > Open recent): sessions and databases opened, newest first, kept
// per user in user_config_file("recent.json"):
//   {"format": "haptoscope.recent.v1", "files": [{"kind": "session", "path": "/abs/a.hsession"}, ...]}
// A missing file is an empty list; a corrupt one is an error naming the file and the field (the
// viewer logs it, keeps the bad file as recent.json.bad and starts with an empty list).

#include <string>
#include <vector>

#include "core/common/result.hpp"

namespace haptoscope::widgets {

inline constexpr const char* kRecentFormat = "haptoscope.recent.v1";
inline constexpr std::size_t kMaxRecentFiles = 10;

enum class RecentKind { session, database };

struct RecentFile {
  RecentKind kind = RecentKind::session;
  std::string path;  // absolute
  bool operator==(const RecentFile&) const = default;
};

struct RecentFiles {
  std::vector<RecentFile> files;  // newest first, at most kMaxRecentFiles, no duplicates

  // Puts (kind, absolute path) first, dropping an earlier entry of the same file and the oldest ones.
  void add(RecentKind kind, const std::string& path);
  void remove(RecentKind kind, const std::string& path);
  [[nodiscard]] std::vector<std::string> of_kind(RecentKind kind) const;  // newest first
};

[[nodiscard]] const char* to_string(RecentKind kind);
[[nodiscard]] Result<RecentFiles> load_recent_files(const std::string& path);  // missing: empty list
// Written to a temporary file next to `path`, then renamed over it (a crash never leaves half a file).
[[nodiscard]] Status save_recent_files(const RecentFiles& recent, const std::string& path);

// The viewer's store: the list plus where it persists (empty path: not persisted, e.g. headless).
struct RecentFilesStore {
  std::string path;
  RecentFiles list;
  // Loads `path`; on a corrupt file renames it to path + ".bad" and returns the load error (the list
  // is then empty). A missing file is no error.
  [[nodiscard]] Status load(const std::string& file);
  // add() then save; the error (if any) names the file.
  [[nodiscard]] Status note_opened(RecentKind kind, const std::string& opened);
};

}  // namespace haptoscope::widgets
