#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <mutex>
#include <string>

namespace lasyn {

// Progress of a long loop, shown by the console (core/console.hpp): every step and the end
// are passed on, one at a time, however many threads advance it. A loop left unfinished (an
// error is on its way to the user) reports its end with fewer steps done than its total.
class Progress {
 public:
  Progress(std::string label, std::size_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(std::size_t steps = 1);

 private:
  void show(std::size_t done, bool finished);

  std::string label_;
  std::size_t total_;
  std::atomic<std::size_t> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace lasyn
