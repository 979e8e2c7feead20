#pragma once

// How library code talks to the person running it. The stages never write to standard output
// or standard error themselves: they hand what they have to say to the console, and the
// program decides how it shows. The command line installs one that prints results on
// standard output and draws progress, notes and warnings on standard error
// (cli/terminal_console.hpp); without one nothing is shown (tests, benchmarks, other programs
// built on the libraries).
#include <cstddef>
#include <string_view>

namespace lasyn {

// A counted loop's state (core/progress.hpp).
struct ProgressCount {
  std::string_view label;
  std::size_t done = 0, total = 0;
  double elapsed_seconds = 0;
  bool finished = false;  // the last call for this loop; done < total when it was abandoned
};

class Console {
 public:
  virtual ~Console() = default;
  // What a stage did: a heading, its summary, a line per item it finished.
  virtual void print(std::string_view text) = 0;
  // How a long step goes (a training iteration), and warnings: one line each.
  virtual void note(std::string_view line) = 0;
  // At every step of a counted loop, from any thread, and once more when it ends.
  virtual void progress(const ProgressCount& count) = 0;
};

// The installed console, or one that shows nothing.
Console& console();
// Installs `console` (not owned; it must outlive its use), or nullptr for none.
void set_console(Console* console);

}  // namespace lasyn
