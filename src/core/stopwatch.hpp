#pragma once

#include <chrono>

namespace lasyn {

// Wall-clock seconds since construction or the last restart, for the timings reports print
// (never for results: they must not depend on time).
class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void restart() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace lasyn
