#include "widgets/viewer_log.hpp"

#include <chrono>
#include <cstdio>

namespace haptoscope::widgets {

namespace {
double now_seconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}
constexpr std::size_t kMaxLines = 2000;
}  // namespace

ViewerLog::ViewerLog() : start_(now_seconds()) {}

void ViewerLog::print(const LogLine& line) {
  if (line.level != LogLevel::info)
    std::fprintf(stderr, "haptoscope: %s%s\n",
                 line.level == LogLevel::error ? "" : "warning: ", line.text.c_str());
}

void ViewerLog::add(LogLevel level, std::string text) {
  if (lines_.size() >= kMaxLines) lines_.erase(lines_.begin(), lines_.begin() + kMaxLines / 4);
  lines_.push_back({now_seconds() - start_, level, std::move(text)});
  if (echo_) print(lines_.back());
}

const LogLine* ViewerLog::last_error() const {
  for (auto it = lines_.rbegin(); it != lines_.rend(); ++it)
    if (it->level == LogLevel::error) return &*it;
  return nullptr;
}

}  // namespace haptoscope::widgets
