#include "core/progress.hpp"

#include "core/console.hpp"

namespace lasyn {

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() { show(done_.load(), true); }

void Progress::advance(std::size_t steps) { show(done_.fetch_add(steps) + steps, false); }

void Progress::show(std::size_t done, bool finished) {
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::lock_guard lock(mutex_);
  console().progress({label_, done, total_, elapsed, finished});
}

}  // namespace lasyn
