#include "tests/support/scratch_dir.hpp"

#include <unistd.h>

#include <atomic>
#include <iterator>

namespace lasyn::testing_support {

ScratchDir::ScratchDir(const std::string& name) {
  static std::atomic<int> made{0};
  path_ = fs::temp_directory_path() /
          ("lasyn_test_" + name + "_" + std::to_string(::getpid()) + "_" + std::to_string(made++));
  fs::remove_all(path_);
  fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
  std::error_code ignored;  // a destructor must not throw
  fs::remove_all(path_, ignored);
}

std::size_t ScratchDir::entries() const {
  return static_cast<std::size_t>(
      std::distance(fs::directory_iterator(path_), fs::directory_iterator()));
}

}  // namespace lasyn::testing_support
