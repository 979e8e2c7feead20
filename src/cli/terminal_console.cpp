#include "cli/terminal_console.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace lasyn {
namespace {

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

}  // namespace

TerminalConsole::TerminalConsole() : terminal_(::isatty(STDERR_FILENO) == 1) {}

void TerminalConsole::print(std::string_view text) {
  const std::lock_guard lock(mutex_);
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fflush(stdout);
}

void TerminalConsole::note(std::string_view line) {
  const std::lock_guard lock(mutex_);
  fmt::print(stderr, "{}\n", line);
}

void TerminalConsole::progress(const ProgressCount& count) {
  const auto now = std::chrono::steady_clock::now();
  const auto interval = terminal_ ? std::chrono::milliseconds(100) : std::chrono::seconds(5);
  const std::lock_guard lock(mutex_);
  if (count.finished) {
    // An abandoned loop leaves no summary line behind, only the end of its bar's line.
    if (count.done >= count.total)
      draw(count);
    else if (terminal_ && drawn_ == count.label)
      std::fputc('\n', stderr);
    drawn_.clear();
    current_.clear();
    return;
  }
  if (current_ != count.label) {  // a new loop: its first line waits an interval, as later ones
    current_ = count.label;
    last_draw_ = now;
    return;
  }
  if (now - last_draw_ < interval) return;
  last_draw_ = now;
  draw(count);
}

void TerminalConsole::draw(const ProgressCount& count) {
  const double fraction =
      count.total == 0 ? 1.0 : static_cast<double>(count.done) / static_cast<double>(count.total);
  std::string timing = "elapsed " + clock_text(count.elapsed_seconds);
  if (!count.finished && count.done > 0)
    timing = "ETA " + clock_text(count.elapsed_seconds * (1.0 - fraction) / fraction);
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    fmt::print(stderr, "\r{} [{}{}] {}/{} {}\033[K{}", count.label, std::string(filled, '#'),
               std::string(kWidth - filled, ' '), count.done, count.total, timing,
               count.finished ? "\n" : "");
    drawn_ = count.label;
  } else {
    fmt::print(stderr, "{}: {}/{} ({:.0f}%) {}\n", count.label, count.done, count.total,
               100.0 * fraction, timing);
  }
  std::fflush(stderr);
}

}  // namespace lasyn
