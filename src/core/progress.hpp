#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace lasyn {

// Progress of a long loop on stderr: a bar with ETA redrawn in place on a terminal, and one
// line every few seconds otherwise (logs, CI). Safe to advance from several threads.
class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::size_t steps = 1);

 private:
  void draw(std::size_t done, bool final);

  std::string label_;
  std::size_t total_;
  bool terminal_;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace lasyn
