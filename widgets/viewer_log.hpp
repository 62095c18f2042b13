#pragma once
// The viewer's message log (Log panel, status line): timestamped lines, GUI thread only.

#include <string>
#include <vector>

namespace haptoscope::widgets {

enum class LogLevel { info, warning, error };

struct LogLine {
  double seconds = 0.0;  // since the log was created
  LogLevel level = LogLevel::info;
  std::string text;
};

class ViewerLog {
 public:
  ViewerLog();
  void add(LogLevel level, std::string text);  // also printed to stderr for warnings and errors
  // Whether add() prints warnings and errors (default on). The headless renderer turns it off while a
  // document opens: it prints the returned failure itself, once.
  void set_echo(bool echo) { echo_ = echo; }
  static void print(const LogLine& line);  // to stderr, as add() echoes it
  void info(std::string text) { add(LogLevel::info, std::move(text)); }
  void warning(std::string text) { add(LogLevel::warning, std::move(text)); }
  void error(std::string text) { add(LogLevel::error, std::move(text)); }
  [[nodiscard]] const std::vector<LogLine>& lines() const { return lines_; }
  [[nodiscard]] const LogLine* last_error() const;  // newest error line, nullptr if none

 private:
  double start_ = 0.0;
  bool echo_ = true;
  std::vector<LogLine> lines_;
};

}  // namespace haptoscope::widgets
