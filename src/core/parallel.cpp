#include "core/parallel.hpp"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <exception>
#include <mutex>

namespace lasyn {

void parallel_for(std::size_t count, const std::function<void(std::size_t)>& body,
                  unsigned threads) {
  std::mutex mutex;
  std::size_t failed_index = count;
  std::exception_ptr failure;
  const auto loop = [&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1),
                      [&](const tbb::blocked_range<std::size_t>& range) {
                        for (std::size_t i = range.begin(); i != range.end(); ++i) {
                          try {
                            body(i);
                          } catch (...) {
                            const std::lock_guard lock(mutex);
                            if (i < failed_index) {
                              failed_index = i;
                              failure = std::current_exception();
                            }
                          }
                        }
                      });
  };
  if (threads == 0 || count < 2) {
    loop();  // in the arena the caller runs in: nested loops share its threads
  } else {
    tbb::task_arena(static_cast<int>(threads)).execute(loop);
  }
  if (failure) std::rethrow_exception(failure);
}

void parallel_for_chunks(std::size_t count, std::size_t chunk,
                         const std::function<void(std::size_t, std::size_t)>& body) {
  parallel_for((count + chunk - 1) / chunk,
               [&](std::size_t k) { body(k * chunk, std::min(count, (k + 1) * chunk)); });
}

struct ThreadLimit::Control {
  explicit Control(unsigned threads)
      : control(tbb::global_control::max_allowed_parallelism, threads) {}
  tbb::global_control control;
};

ThreadLimit::ThreadLimit(unsigned threads)
    : control_(threads == 0 ? nullptr : std::make_unique<Control>(threads)) {}

ThreadLimit::~ThreadLimit() = default;

}  // namespace lasyn
