#pragma once
// The SQL schema of format version 1 (sessions/FORMAT.md) and the table/column list the reader
// checks before it queries anything. All SQL is compiled into the program; none is read from files.

#include <span>
#include <string_view>

namespace haptoscope::session::detail {

struct TableSpec {
  std::string_view name;
  std::span<const std::string_view> columns;
};

// CREATE TABLE / CREATE TRIGGER statements of the current format, run in one transaction.
[[nodiscard]] const char* schema_sql();

// Every table of the current format with the columns the reader relies on.
[[nodiscard]] std::span<const TableSpec> schema_tables();

}  // namespace haptoscope::session::detail
