#pragma once
// Private to the database module: writes a new database file aside (the caller renames it over the
// target when everything is in). Journal off and no syncs while writing: the file is either
// finished, synced and renamed, or abandoned.

#include <string>

#include "core/database/database.hpp"
#include "core/database/db_sqlite.hpp"

namespace haptoscope::database::detail {

class DbWriter {
 public:
  // Creates `path` (which must not exist), the schema and an open transaction.
  [[nodiscard]] static Result<DbWriter> create(const std::string& path, const DatabaseParams& params);

  // Inserts a freshly built object.
  [[nodiscard]] Status add(const ObjectInfo& info, const ObjectModel& model);
  // Copies the row of `name` from an opened old database bit for bit, then refreshes its
  // descriptive metadata (source, licence, mesh path, tags) from `current`.
  [[nodiscard]] Status copy(sqlite3* old_db, const std::string& old_path, const ObjectInfo& current);
  // Writes meta (with the content hash), commits, closes and fsyncs the file.
  [[nodiscard]] Status finish(const std::string& content_hash);

 private:
  DbWriter(DbHandle db, std::string path) : db_(std::move(db)), path_(std::move(path)) {}
  DbHandle db_;
  std::string path_;
  DatabaseParams params_;
};

}  // namespace haptoscope::database::detail
