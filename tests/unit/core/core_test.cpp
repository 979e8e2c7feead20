// The small core utilities: seeded randomness, parallel loops, atomic files, text lines.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/distribution.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "core/rng.hpp"
#include "core/text_lines.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::ScratchDir;
namespace fs = std::filesystem;

TEST(Rng, SequenceIsFixedBySeed) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    EXPECT_NE(x, c.next_u64());
  }
  // The numbers themselves are part of the corpus's reproducibility: pin the first one.
  EXPECT_EQ(Rng(0).next_u64(), 0x99ec5f36cb75f2b4ULL);
}

TEST(Rng, ForkDependsOnlyOnSeedAndStream) {
  Rng used(9);
  used.next_u64();
  EXPECT_EQ(used.fork(3).next_u64(), Rng(9).fork(3).next_u64());
  EXPECT_NE(Rng(9).fork(3).next_u64(), Rng(9).fork(4).next_u64());
}

TEST(Rng, DistributionsHaveTheirMoments) {
  Rng rng(1);
  constexpr int n = 200000;
  double sum = 0, sum2 = 0, usum = 0, lsum = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.normal();
    sum += x;
    sum2 += x * x;
    usum += rng.uniform();
    lsum += rng.lognormal_mean_cv(5.0, 0.4);
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
  EXPECT_NEAR(usum / n, 0.5, 0.005);
  EXPECT_NEAR(lsum / n, 5.0, 0.03);
  for (int i = 0; i < 1000; ++i) {
    const int k = rng.integer(-2, 3);
    EXPECT_GE(k, -2);
    EXPECT_LE(k, 3);
  }
}

TEST(Parallel, RunsEveryIndexOnceAndRethrowsTheLowestFailure) {
  std::vector<std::atomic<int>> hits(1000);
  parallel_for(
      hits.size(), [&](std::size_t i) { ++hits[i]; }, 2);
  for (const auto& h : hits) EXPECT_EQ(h.load(), 1);
  EXPECT_THAT(
      [] {
        parallel_for(
            100,
            [](std::size_t i) {
              if (i % 10 == 7) throw std::runtime_error("item " + std::to_string(i));
            },
            2);
      },
      testing::ThrowsMessage<std::runtime_error>(testing::StrEq("item 7")));
}

// Whether a two-item loop on two threads runs its items at the same time: each item waits (up
// to 2 s) for the other to arrive, which only happens when they run concurrently.
bool runs_concurrently() {
  std::atomic<int> arrived{0}, met{0};
  parallel_for(
      2,
      [&](std::size_t) {
        ++arrived;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
        while (arrived < 2 && std::chrono::steady_clock::now() < deadline)
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        if (arrived == 2) ++met;
      },
      2);
  return met == 2;
}

// A loop inside a loop spread over threads stays on its caller's thread; one inside a loop of a
// single item, and one at the top, spread.
TEST(Parallel, NestedLoopsRunOnTheirCallersThread) {
  std::vector<std::thread::id> outer(4);
  std::vector<std::set<std::thread::id>> inner(4);
  parallel_for(
      4,
      [&](std::size_t i) {
        outer[i] = std::this_thread::get_id();
        parallel_for(
            20, [&](std::size_t) { inner[i].insert(std::this_thread::get_id()); }, 2);
      },
      2);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(inner[i], std::set{outer[i]}) << i;
  bool nested_in_single = false;
  parallel_for(
      1, [&](std::size_t) { nested_in_single = runs_concurrently(); }, 2);
  EXPECT_TRUE(nested_in_single);
  EXPECT_TRUE(runs_concurrently());
}

TEST(Files, WriteAtomicallyLeavesNothingBehindOnFailure) {
  const ScratchDir scratch("files");
  const fs::path& dir = scratch.path();
  const fs::path target = dir / "sub" / "out.txt";
  write_file(target, "first");
  EXPECT_EQ(read_file(target), "first");
  EXPECT_THROW(write_atomically(target,
                                [](const fs::path& temporary) {
                                  write_file(temporary, "half");
                                  throw Error("interrupted");
                                }),
               Error);
  EXPECT_EQ(read_file(target), "first");  // the old content survives
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "sub"), fs::directory_iterator()), 1);
  EXPECT_THAT([&] { read_file(dir / "missing"); },
              testing::ThrowsMessage<Error>(testing::HasSubstr("missing: cannot open")));
  EXPECT_THAT([&] { read_file(dir); },
              testing::ThrowsMessage<Error>(testing::HasSubstr("is a directory")));
}

TEST(TextLines, CountsLinesAndSplitsTokens) {
  TextLines lines("a b\r\n\n\tc  d \nlast", "f.txt");
  EXPECT_EQ(*lines.next(), "a b");
  EXPECT_EQ(lines.line_number(), 1u);
  EXPECT_EQ(*lines.next(), "");
  std::string_view third = *lines.next();
  EXPECT_EQ(next_token(third), "c");
  EXPECT_EQ(next_token(third), "d");
  EXPECT_EQ(next_token(third), "");
  EXPECT_EQ(*lines.next(), "last");
  EXPECT_STREQ(lines.error("bad").what(), "f.txt:4: bad");
  EXPECT_FALSE(lines.next());
}

TEST(TextLines, NumbersParseWholeTokensOnly) {
  EXPECT_EQ(parse_finite_double("1.5"), 1.5);
  EXPECT_EQ(parse_finite_double("+2"), 2.0);
  EXPECT_EQ(parse_finite_double("-1e-3"), -1e-3);
  EXPECT_FALSE(parse_finite_double("1.5x"));
  EXPECT_FALSE(parse_finite_double("nan"));
  EXPECT_FALSE(parse_finite_double("inf"));
  EXPECT_FALSE(parse_finite_double("1e999"));
  EXPECT_FALSE(parse_finite_double(""));
  EXPECT_FALSE(parse_finite_double("+-1"));
  EXPECT_EQ(parse_int64("-12"), -12);
  EXPECT_FALSE(parse_int64("99999999999999999999"));
  EXPECT_FALSE(parse_int64("1.0"));
  for (double x : {0.1, 1.0 / 3.0, -123.456e-7, 1e300})
    EXPECT_EQ(parse_finite_double(format_double(x)), x);
}

TEST(Distribution, QuantilesInterpolateOrderStatistics) {
  const Distribution d = summarize({5, 1, 4, 2, 3});
  EXPECT_EQ(d.count, 5u);
  EXPECT_DOUBLE_EQ(d.mean, 3);
  EXPECT_DOUBLE_EQ(d.min, 1);
  EXPECT_DOUBLE_EQ(d.max, 5);
  EXPECT_DOUBLE_EQ(d.median, 3);
  EXPECT_DOUBLE_EQ(d.p25, 2);
  EXPECT_DOUBLE_EQ(d.p5, 1.2);
  EXPECT_DOUBLE_EQ(d.p95, 4.8);
  EXPECT_EQ(summarize({}).count, 0u);
}

}  // namespace
}  // namespace lasyn
