#include "core/console.hpp"

#include <atomic>

namespace lasyn {
namespace {

class SilentConsole : public Console {
 public:
  void print(std::string_view) override {}
  void note(std::string_view) override {}
  void progress(const ProgressCount&) override {}
};

SilentConsole silent;
std::atomic<Console*> installed{&silent};

}  // namespace

Console& console() { return *installed.load(); }

void set_console(Console* console) { installed.store(console ? console : &silent); }

}  // namespace lasyn
