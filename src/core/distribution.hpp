#pragma once

#include <cstddef>
#include <vector>

namespace lasyn {

// Summary of a sample of values: count, mean and quantiles (linear interpolation between
// order statistics). All fields are 0 for an empty sample.
struct Distribution {
  std::size_t count = 0;
  double mean = 0, min = 0, p5 = 0, p25 = 0, median = 0, p75 = 0, p95 = 0, max = 0;
};

Distribution summarize(std::vector<double> values);

}  // namespace lasyn
