#include "core/storage/untrusted_file.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/storage/sqlite_handle.hpp"

namespace haptoscope::storage {
namespace {

namespace fs = std::filesystem;

std::uint32_t big_endian_u32(const std::array<unsigned char, kSqliteHeaderBytes>& h, std::size_t at) {
  return (std::uint32_t{h[at]} << 24) | (std::uint32_t{h[at + 1]} << 16) | (std::uint32_t{h[at + 2]} << 8) |
         std::uint32_t{h[at + 3]};
}

}  // namespace

std::string hex32(std::uint32_t v) {
  std::array<char, 16> buf{};
  std::snprintf(buf.data(), buf.size(), "0x%08X", v);
  return buf.data();
}

bool exists_nonempty(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && fs::file_size(path, ec) > 0 && !ec;
}

std::string file_uri(const std::string& path, const char* query) {
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  const std::string p = ec ? path : abs.string();
  std::string uri = "file:";
  for (unsigned char c : p) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '/' || c == '-' || c == '_' || c == '.' || c == '~';
    if (plain) {
      uri += static_cast<char>(c);
    } else {
      std::array<char, 4> buf{};
      std::snprintf(buf.data(), buf.size(), "%%%02X", c);
      uri += buf.data();
    }
  }
  return uri + query;
}

Result<SqliteHeader> read_sqlite_header(const std::string& path, std::string_view noun) {
  const std::string not_ours = ", not a Haptoscope " + std::string(noun);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return make_error(path, "", "no such file");
  if (!fs::is_regular_file(st)) return make_error(path, "", "not a regular file" + not_ours);
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) return make_error(path, "", "cannot read size: " + ec.message());
  if (size == 0) return make_error(path, "", "empty file (0 bytes)" + not_ours);

  std::array<unsigned char, kSqliteHeaderBytes> h{};
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(path, "", "cannot open for reading");
  in.read(reinterpret_cast<char*>(h.data()), static_cast<std::streamsize>(h.size()));
  const auto got = static_cast<std::size_t>(in.gcount());
  static constexpr char kMagic[] = "SQLite format 3";  // 16 bytes with the terminating NUL
  if (got < kSqliteHeaderBytes || std::memcmp(h.data(), kMagic, sizeof(kMagic)) != 0)
    return make_error(path, "", "not an SQLite file (bad header)" + not_ours);

  SqliteHeader header;
  header.file_bytes = size;
  header.application_id = big_endian_u32(h, 68);
  header.user_version = big_endian_u32(h, 60);
  const std::uint32_t page_size_raw = (std::uint32_t{h[16]} << 8) | std::uint32_t{h[17]};
  header.page_size = page_size_raw == 1 ? 65536 : page_size_raw;
  header.page_count = big_endian_u32(h, 28);
  header.page_count_valid = std::memcmp(h.data() + 24, h.data() + 92, 4) == 0;
  return header;
}

void harden(sqlite3* db, const HardeningLimits& limits) {
  sqlite3_extended_result_codes(db, 1);
  sqlite3_db_config(db, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_TRIGGER, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_VIEW, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_DQS_DDL, 0, nullptr);
  sqlite3_db_config(db, SQLITE_DBCONFIG_DQS_DML, 0, nullptr);
  if (limits.no_checkpoint_on_close) sqlite3_db_config(db, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr);
  if (limits.max_length > 0) sqlite3_limit(db, SQLITE_LIMIT_LENGTH, limits.max_length);
  if (limits.sql_length > 0) sqlite3_limit(db, SQLITE_LIMIT_SQL_LENGTH, limits.sql_length);
  sqlite3_limit(db, SQLITE_LIMIT_COLUMN, 64);
  sqlite3_limit(db, SQLITE_LIMIT_EXPR_DEPTH, 32);
  sqlite3_limit(db, SQLITE_LIMIT_COMPOUND_SELECT, 4);
  if (limits.vdbe_ops > 0) sqlite3_limit(db, SQLITE_LIMIT_VDBE_OP, limits.vdbe_ops);
  if (limits.function_args > 0) sqlite3_limit(db, SQLITE_LIMIT_FUNCTION_ARG, limits.function_args);
  sqlite3_limit(db, SQLITE_LIMIT_ATTACHED, 0);
  if (limits.like_pattern_length > 0)
    sqlite3_limit(db, SQLITE_LIMIT_LIKE_PATTERN_LENGTH, limits.like_pattern_length);
  sqlite3_limit(db, SQLITE_LIMIT_VARIABLE_NUMBER, 16);
  sqlite3_limit(db, SQLITE_LIMIT_TRIGGER_DEPTH, 1);
  sqlite3_limit(db, SQLITE_LIMIT_WORKER_THREADS, 0);
  if (limits.busy_timeout_ms > 0) sqlite3_busy_timeout(db, limits.busy_timeout_ms);
}

Result<std::int64_t> pragma_int(sqlite3* db, const std::string& path, const char* sql) {
  Statement s(db, sql);
  if (!s.valid())
    return make_error(path, "", "damaged or not an SQLite database (SQLite: " + s.error() + ")");
  const int rc = s.step();
  if ((rc & 0xff) == SQLITE_BUSY || (rc & 0xff) == SQLITE_LOCKED)
    return make_error(path, "", "the session is locked by another process (still busy after 2 s)");
  if (rc != SQLITE_ROW)
    return make_error(path, "", "damaged or not an SQLite database (SQLite: " + last_error(db) + ")");
  return s.column_int(0);
}

}  // namespace haptoscope::storage
