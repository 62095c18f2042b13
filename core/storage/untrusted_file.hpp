#pragma once
// What every store does before and while it opens a file from someone else: file and SQLite header
// checks without SQLite, the defensive connection configuration with bounded limits, and "file:"
// URIs. Included only by .cpp files of the storing modules.

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "core/common/result.hpp"

namespace haptoscope::storage {

inline constexpr std::size_t kSqliteHeaderBytes = 100;

// Fields of the 100-byte SQLite header (all big-endian in the file).
struct SqliteHeader {
  std::uintmax_t file_bytes = 0;
  std::uint32_t application_id = 0;  // offset 68
  std::uint32_t user_version = 0;    // offset 60
  std::uint64_t page_size = 0;       // offset 16 (1 means 65536)
  std::uint32_t page_count = 0;      // offset 28
  bool page_count_valid = false;     // "version-valid-for" (92) equals the change counter (24)
};

// Checks that `path` exists, is a regular non-empty file and starts with the SQLite magic, and
// reads its header. `noun` names what the file should be ("session", "database") in the messages,
// e.g. "FILE: not an SQLite file (bad header), not a Haptoscope session".
[[nodiscard]] Result<SqliteHeader> read_sqlite_header(const std::string& path, std::string_view noun);

// "0x48415054".
[[nodiscard]] std::string hex32(std::uint32_t v);

// True when `path` is a regular file with at least one byte (used for -wal / -journal sidecars).
[[nodiscard]] bool exists_nonempty(const std::string& path);

// "file:" URI of the absolute path, every byte outside the unreserved set percent-encoded (paths
// may hold ? # %), followed by `query` (e.g. "?immutable=1").
[[nodiscard]] std::string file_uri(const std::string& path, const char* query);

// Limits of a defensive connection; 0 leaves SQLite's default.
struct HardeningLimits {
  int max_length = 0;                   // SQLITE_LIMIT_LENGTH (largest value)
  int sql_length = 0;                   // SQLITE_LIMIT_SQL_LENGTH
  int vdbe_ops = 0;                     // SQLITE_LIMIT_VDBE_OP
  int function_args = 0;                // SQLITE_LIMIT_FUNCTION_ARG
  int like_pattern_length = 0;          // SQLITE_LIMIT_LIKE_PATTERN_LENGTH
  int busy_timeout_ms = 0;              // sqlite3_busy_timeout
  bool no_checkpoint_on_close = false;  // SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE
};

// Defensive mode, trusted_schema off, no extensions, triggers, views or double-quoted strings;
// COLUMN 64, EXPR_DEPTH 32, COMPOUND_SELECT 4, ATTACHED 0, VARIABLE_NUMBER 16, TRIGGER_DEPTH 1,
// WORKER_THREADS 0, and `limits`.
void harden(sqlite3* db, const HardeningLimits& limits);

// The single integer a PRAGMA returns. Errors name `path`: "damaged or not an SQLite database
// (SQLite: ...)" or "the session is locked by another process (still busy after 2 s)".
[[nodiscard]] Result<std::int64_t> pragma_int(sqlite3* db, const std::string& path, const char* sql);

}  // namespace haptoscope::storage
