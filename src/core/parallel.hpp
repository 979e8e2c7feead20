#pragma once

// The one thread pool of the program: TBB's workers, shared by every parallel loop of every
// library (the ray tracer's tiles, the rig's markers, the trainer's utterances, ...), so that
// loops nested inside loops share the cores instead of each starting threads of their own.
#include <cstddef>
#include <functional>
#include <memory>

namespace lasyn {

// Runs body(i) for every i in [0, count), on at most `threads` threads (0: as many as the
// pool has). Items are independent, so results written by index are the same whatever the
// thread count. If bodies throw, the exception of the lowest failing index is rethrown after
// the loop, so the error a user sees does not depend on scheduling either.
void parallel_for(std::size_t count, const std::function<void(std::size_t)>& body,
                  unsigned threads = 0);

// Runs body(begin, end) over [0, count) cut into consecutive runs of `chunk` items (the last
// one shorter), the runs in parallel as parallel_for runs its items: for items too cheap to
// schedule one by one, such as a mesh's vertices.
void parallel_for_chunks(std::size_t count, std::size_t chunk,
                         const std::function<void(std::size_t, std::size_t)>& body);

// While it lives, every parallel loop of the process runs on at most `threads` threads (0: one
// per core): what a command's --threads sets. The most restrictive of several alive wins.
class ThreadLimit {
 public:
  explicit ThreadLimit(unsigned threads);
  ~ThreadLimit();
  ThreadLimit(const ThreadLimit&) = delete;
  ThreadLimit& operator=(const ThreadLimit&) = delete;

 private:
  struct Control;
  std::unique_ptr<Control> control_;
};

}  // namespace lasyn
