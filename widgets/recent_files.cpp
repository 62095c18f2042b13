#include "widgets/recent_files.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace haptoscope::widgets {

namespace fs = std::filesystem;

namespace {

std::string absolute_path(const std::string& path) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  return ec ? path : abs.lexically_normal().string();
}

}  // namespace

const char* to_string(RecentKind kind) { return kind == RecentKind::session ? "session" : "database"; }

void RecentFiles::add(RecentKind kind, const std::string& path) {
  const RecentFile entry{kind, absolute_path(path)};
  std::erase(files, entry);
  files.insert(files.begin(), entry);
  if (files.size() > kMaxRecentFiles) files.resize(kMaxRecentFiles);
}

void RecentFiles::remove(RecentKind kind, const std::string& path) {
  std::erase(files, RecentFile{kind, absolute_path(path)});
}

std::vector<std::string> RecentFiles::of_kind(RecentKind kind) const {
  std::vector<std::string> out;
  for (const RecentFile& f : files)
    if (f.kind == kind) out.push_back(f.path);
  return out;
}

Result<RecentFiles> load_recent_files(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return RecentFiles{};
  std::ifstream in(path);
  if (!in) return make_error(path, "", "cannot read the recent-files list");
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str(), nullptr, false);
  if (j.is_discarded()) return make_error(path, "", "not valid JSON (expected a recent-files list)");
  if (!j.is_object()) return make_error(path, "", "expected a JSON object");
  if (!j.contains("format") || j["format"] != kRecentFormat)
    return make_error(path, "format", std::string("expected \"") + kRecentFormat + "\"");
  if (!j.contains("files") || !j["files"].is_array()) return make_error(path, "files", "expected an array");
  RecentFiles recent;
  for (std::size_t i = 0; i < j["files"].size(); ++i) {
    const auto& f = j["files"][i];
    const std::string field = "files[" + std::to_string(i) + "]";
    if (!f.is_object()) return make_error(path, field, "expected an object with kind and path");
    if (!f.contains("kind") || !f["kind"].is_string() || (f["kind"] != "session" && f["kind"] != "database"))
      return make_error(path, field + ".kind", "expected \"session\" or \"database\"");
    if (!f.contains("path") || !f["path"].is_string() || f["path"].get<std::string>().empty())
      return make_error(path, field + ".path", "expected a file path");
    const RecentFile entry{f["kind"] == "session" ? RecentKind::session : RecentKind::database,
                           f["path"].get<std::string>()};
    if (std::find(recent.files.begin(), recent.files.end(), entry) == recent.files.end() &&
        recent.files.size() < kMaxRecentFiles)
      recent.files.push_back(entry);
  }
  return recent;
}

Status save_recent_files(const RecentFiles& recent, const std::string& path) {
  nlohmann::ordered_json j;
  j["format"] = kRecentFormat;
  j["files"] = nlohmann::ordered_json::array();
  for (const RecentFile& f : recent.files)
    j["files"].push_back({{"kind", to_string(f.kind)}, {"path", f.path}});
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) return make_error(path, "", "cannot write the recent-files list");
    out << j.dump(2) << "\n";
    if (!out) return make_error(path, "", "write failed");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return make_error(path, "", "cannot replace the recent-files list: " + ec.message());
  return ok_status();
}

Status RecentFilesStore::load(const std::string& file) {
  path = file;
  list = {};
  if (path.empty()) return ok_status();
  auto loaded = load_recent_files(path);
  if (loaded) {
    list = std::move(*loaded);
    return ok_status();
  }
  std::error_code ec;
  fs::rename(path, path + ".bad", ec);  // kept for the user; the next save starts a fresh list
  return loaded.error();
}

Status RecentFilesStore::note_opened(RecentKind kind, const std::string& opened) {
  list.add(kind, opened);
  if (path.empty()) return ok_status();
  return save_recent_files(list, path);
}

}  // namespace haptoscope::widgets
