#include "core/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace lasyn {
namespace {

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

}  // namespace

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)),
      total_(total),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

// An unfinished loop (an error is on its way to the user) leaves no summary line behind, only
// the end of the bar's line on a terminal.
Progress::~Progress() {
  if (done_.load() >= total_) {
    draw(done_.load(), true);
  } else if (terminal_) {
    std::fputc('\n', stderr);
  }
}

void Progress::advance(std::size_t steps) {
  const std::size_t done = done_.fetch_add(steps) + steps;
  const auto now = std::chrono::steady_clock::now();
  const auto interval = terminal_ ? std::chrono::milliseconds(100) : std::chrono::seconds(5);
  std::lock_guard lock(mutex_);
  if (now - last_draw_ < interval) return;
  last_draw_ = now;
  draw(done, false);
}

void Progress::draw(std::size_t done, bool final) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fraction =
      total_ == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total_);
  std::string timing = "elapsed " + clock_text(elapsed);
  if (!final && done > 0) timing = "ETA " + clock_text(elapsed * (1.0 - fraction) / fraction);
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    std::fprintf(stderr, "\r%s [%s%s] %zu/%zu %s\033[K%s", label_.c_str(),
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, ' ').c_str(), done,
                 total_, timing.c_str(), final ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s: %zu/%zu (%.0f%%) %s\n", label_.c_str(), done, total_,
                 100.0 * fraction, timing.c_str());
  }
  std::fflush(stderr);
}

}  // namespace lasyn
