#pragma once
// RAII owners for sqlite3* and sqlite3_stmt*, and the few helpers every SQLite store shares.
// Included only by .cpp files of the storing modules: SQLite never appears in a public header.

#include <sqlite3.h>

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace haptoscope::storage {

struct DbCloser {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
using DbHandle = std::unique_ptr<sqlite3, DbCloser>;

struct StmtFinalizer {
  void operator()(sqlite3_stmt* stmt) const { sqlite3_finalize(stmt); }
};

// A prepared statement. SQL text always comes from compiled-in string constants, never from a file.
class Statement {
 public:
  Statement() = default;
  // Returns an empty statement on failure; error() then holds SQLite's message.
  Statement(sqlite3* db, std::string_view sql);

  [[nodiscard]] bool valid() const { return stmt_ != nullptr; }
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] sqlite3_stmt* get() const { return stmt_.get(); }

  // Bind by 1-based index; false on failure.
  bool bind_int64(int index, std::int64_t value);
  bool bind_double(int index, double value);
  bool bind_text(int index, std::string_view text);
  bool bind_blob(int index, std::span<const std::uint8_t> bytes);  // empty: a zero-length BLOB
  bool bind_null(int index);

  // SQLITE_ROW, SQLITE_DONE or an error code.
  int step();
  void reset();

  // Columns of the current row (0-based).
  [[nodiscard]] std::int64_t column_int(int i) const;
  [[nodiscard]] double column_double(int i) const;
  [[nodiscard]] std::string column_text(int i) const;
  [[nodiscard]] std::span<const std::uint8_t> column_blob(int i) const;  // valid until the next step
  [[nodiscard]] int column_type(int i) const;

 private:
  std::unique_ptr<sqlite3_stmt, StmtFinalizer> stmt_;
  std::string error_;
};

// Runs SQL without results (compiled-in constants only). Returns "" on success, else the message.
std::string exec(sqlite3* db, const char* sql);

// The connection's last error message, or a generic text for a null handle.
[[nodiscard]] std::string last_error(sqlite3* db);

}  // namespace haptoscope::storage
