// How fast the studentized range is: CDF (and upper tail) and quantile evaluations per second
// at a few (k, df), from df = 2 to infinity, on one thread. Tukey's HSD of k groups costs one
// quantile and k (k - 1) / 2 upper tails.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "statistics/studentized_range.hpp"
#include "tests/bench/bench_markdown.hpp"

namespace {

using namespace lasyn;

// Calls per second of f over `calls` calls; `sink` keeps the results alive.
template <class F>
double rate(int calls, const F& f, double& sink) {
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < calls; ++i) sink += f(i);
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  return calls / elapsed.count();
}

}  // namespace

int main() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  bench::MarkdownTable table({"k", "df", "CDF / s", "upper tail / s", "quantile / s"});
  double sink = 0;
  for (const auto& [k_value, df_value] :
       {std::pair(2, 2.0), std::pair(3, 10.0), std::pair(5, 60.0), std::pair(10, 1000.0),
        std::pair(20, 1e5), std::pair(6, kInf)}) {
    const int k = k_value;  // lambdas cannot capture structured bindings under clang 14
    const double df = df_value;
    // q over 1..7 and p over 0.05..0.995, so that both tails are exercised.
    const double cdf = rate(
        400, [&](int i) { return studentized_range_cdf(1 + 0.015 * i, k, df); }, sink);
    const double tail = rate(
        400, [&](int i) { return studentized_range_upper_tail(1 + 0.015 * i, k, df); }, sink);
    const double quantile = rate(
        40, [&](int i) { return studentized_range_quantile(0.05 + 0.02375 * i, k, df); }, sink);
    const std::string df_text = std::isinf(df) ? "inf" : fmt::format("{:g}", df);
    table.row({std::to_string(k), df_text, fmt::format("{:.0f}", cdf), fmt::format("{:.0f}", tail),
               fmt::format("{:.0f}", quantile)});
    std::printf("k %d, df %s: %.0f CDFs/s, %.0f upper tails/s, %.0f quantiles/s\n", k,
                df_text.c_str(), cdf, tail, quantile);
  }
  std::printf("(checksum %g)\n", sink);
  bench::write_markdown_section(
      "## studentized_range_bench: evaluations per second, one thread\n\n" + table.str());
}
