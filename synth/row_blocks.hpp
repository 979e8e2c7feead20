#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "core/parallel.hpp"

namespace lasyn {

// A sum over the rows of a matrix, in parallel yet the same to the last bit whatever the thread
// count: the rows are cut into blocks of a fixed `block_rows`, each block is summed on its own
// by block_sum(first, count) (rows first .. first + count - 1), and the block results are added
// in block order, so the rounding never depends on how the blocks were scheduled.
template <typename Result, typename BlockSum>
Result sum_over_row_blocks(Eigen::Index rows, Eigen::Index block_rows, unsigned threads,
                           Result zero, BlockSum block_sum) {
  std::vector<Result> partial(static_cast<std::size_t>((rows + block_rows - 1) / block_rows), zero);
  parallel_for(
      partial.size(),
      [&](std::size_t b) {
        const Eigen::Index first = static_cast<Eigen::Index>(b) * block_rows;
        partial[b] = block_sum(first, std::min(block_rows, rows - first));
      },
      threads);
  for (const Result& p : partial) zero += p;
  return zero;
}

}  // namespace lasyn
