#pragma once

#include <cstddef>
#include <functional>

namespace lasyn {

// Runs body(i) for every i in [0, count) on `threads` threads (0: one per core). Items are
// independent, so results written by index are the same whatever the thread count. If bodies
// throw, the exception of the lowest failing index is rethrown after all threads stop, so the
// error a user sees does not depend on scheduling either. A parallel_for called from inside one
// that runs on several threads runs on its caller's thread alone: the cores are busy already.
void parallel_for(std::size_t count, const std::function<void(std::size_t)>& body,
                  unsigned threads = 0);

}  // namespace lasyn
