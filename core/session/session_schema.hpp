#pragma once
// The SQL schema of the current format (sessions/FORMAT.md) and the table/column list the reader
// checks before it queries anything. Also used by core/annotation (the annotation tables). All SQL is
// compiled into the program; none is read from files.

#include <span>
#include <string_view>

namespace haptoscope::session::detail {

struct TableSpec {
  std::string_view name;
  std::span<const std::string_view> columns;
};

// CREATE TABLE / CREATE TRIGGER statements of the current format, run in one transaction.
[[nodiscard]] const char* schema_sql();

// What format 2 adds to format 1: the annotation tables and the built-in labels. Run (with
// PRAGMA user_version = 2) in one transaction to upgrade a format 1 file on its first annotation
// write (core/annotation).
[[nodiscard]] const char* annotation_schema_sql();

// Every table of `format_version` (1, 2 or 3) with the columns the reader relies on.
[[nodiscard]] std::span<const TableSpec> schema_tables(int format_version);

// The annotation tables (format 2) with their columns.
[[nodiscard]] std::span<const TableSpec> annotation_tables();

}  // namespace haptoscope::session::detail
