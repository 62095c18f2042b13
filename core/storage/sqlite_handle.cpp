#include "core/storage/sqlite_handle.hpp"

#include <climits>

namespace haptoscope::storage {

Statement::Statement(sqlite3* db, std::string_view sql) {
  sqlite3_stmt* raw = nullptr;
  if (sql.size() > static_cast<std::size_t>(INT_MAX)) {
    error_ = "statement too long";
    return;
  }
  const int rc = sqlite3_prepare_v3(db, sql.data(), static_cast<int>(sql.size()), 0, &raw, nullptr);
  if (rc != SQLITE_OK || raw == nullptr) {
    error_ = last_error(db);
    sqlite3_finalize(raw);
    return;
  }
  stmt_.reset(raw);
}

bool Statement::bind_int64(int index, std::int64_t value) {
  return sqlite3_bind_int64(stmt_.get(), index, static_cast<sqlite3_int64>(value)) == SQLITE_OK;
}

bool Statement::bind_double(int index, double value) {
  return sqlite3_bind_double(stmt_.get(), index, value) == SQLITE_OK;
}

bool Statement::bind_text(int index, std::string_view text) {
  if (text.size() > static_cast<std::size_t>(INT_MAX)) return false;
  return sqlite3_bind_text(stmt_.get(), index, text.data(), static_cast<int>(text.size()),
                           SQLITE_TRANSIENT) == SQLITE_OK;
}

bool Statement::bind_blob(int index, std::span<const std::uint8_t> bytes) {
  if (bytes.size() > static_cast<std::size_t>(INT_MAX)) return false;
  // A zero-length blob must still be a BLOB (not NULL): sqlite3_bind_zeroblob gives exactly that.
  if (bytes.empty()) return sqlite3_bind_zeroblob(stmt_.get(), index, 0) == SQLITE_OK;
  return sqlite3_bind_blob(stmt_.get(), index, bytes.data(), static_cast<int>(bytes.size()),
                           SQLITE_TRANSIENT) == SQLITE_OK;
}

bool Statement::bind_null(int index) { return sqlite3_bind_null(stmt_.get(), index) == SQLITE_OK; }

int Statement::step() { return sqlite3_step(stmt_.get()); }

void Statement::reset() {
  sqlite3_reset(stmt_.get());
  sqlite3_clear_bindings(stmt_.get());
}

std::int64_t Statement::column_int(int i) const { return sqlite3_column_int64(stmt_.get(), i); }

double Statement::column_double(int i) const { return sqlite3_column_double(stmt_.get(), i); }

std::string Statement::column_text(int i) const {
  const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(stmt_.get(), i));
  return t ? std::string(t, static_cast<std::size_t>(sqlite3_column_bytes(stmt_.get(), i))) : std::string();
}

std::span<const std::uint8_t> Statement::column_blob(int i) const {
  const auto* p = static_cast<const std::uint8_t*>(sqlite3_column_blob(stmt_.get(), i));
  const int n = sqlite3_column_bytes(stmt_.get(), i);
  return p && n > 0 ? std::span<const std::uint8_t>(p, static_cast<std::size_t>(n))
                    : std::span<const std::uint8_t>();
}

int Statement::column_type(int i) const { return sqlite3_column_type(stmt_.get(), i); }

std::string exec(sqlite3* db, const char* sql) {
  char* message = nullptr;
  const int rc = sqlite3_exec(db, sql, nullptr, nullptr, &message);
  if (rc == SQLITE_OK) return {};
  std::string text = message != nullptr ? message : sqlite3_errstr(rc);
  sqlite3_free(message);
  return text;
}

std::string last_error(sqlite3* db) {
  if (db == nullptr) return "out of memory";
  return sqlite3_errmsg(db);
}

}  // namespace haptoscope::storage
