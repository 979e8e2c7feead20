#pragma once

// The command line's console (core/console.hpp): results on standard output; notes, warnings
// and progress on standard error, where progress is a bar with ETA redrawn in place on a
// terminal (at most ten times a second) and one line every five seconds otherwise (logs, CI).
#include <chrono>
#include <mutex>
#include <string>

#include "core/console.hpp"

namespace lasyn {

class TerminalConsole : public Console {
 public:
  TerminalConsole();

  void print(std::string_view text) override;
  void note(std::string_view line) override;
  void progress(const ProgressCount& count) override;

 private:
  void draw(const ProgressCount& count);

  bool terminal_;
  std::mutex mutex_;
  std::string current_;  // the label of the loop going on
  std::string drawn_;    // the label of the loop whose bar is on the terminal's last line
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace lasyn
