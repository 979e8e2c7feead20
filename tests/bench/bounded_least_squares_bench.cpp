// How long BoundedLeastSquares::solve takes per video frame on the face rig's problem size:
// 99 marker coordinates, 53 shapes with correlated columns, weights in [0, 1], the rig's ridge
// and pair terms, over a 100 Hz sequence of slowly varying weights (sinusoids of 0.3 to 1.5 Hz
// crossing both bounds). Cold: each frame from the clipped unconstrained minimiser; warm: from
// the previous frame's answer. One benchmark iteration is one frame; the frames are walked
// forwards then backwards, so that the previous frame is always a neighbour. With and without
// the L1 and temporal terms. One thread.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "render/rig/bounded_least_squares.hpp"
#include "tests/bench/bench_markdown.hpp"
#include "tests/bench/per_iteration_reporter.hpp"
#include "tests/support/blendshape_problems.hpp"

namespace {

using Eigen::VectorXd;
using lasyn::BoundedLeastSquares;
using lasyn::BoundedLeastSquaresResult;

constexpr int kRows = 99, kCols = 53, kFrames = 400;

struct Sequence {
  BoundedLeastSquares solver;
  std::vector<VectorXd> b;
};

// range: 0 plain bounded least squares (ridge and pairs only), 1 with mu and tau.
const Sequence& sequence(int terms) {
  static std::map<int, Sequence> made;
  const auto found = made.find(terms);
  if (found != made.end()) return found->second;
  lasyn::Rng rng(53);
  lasyn::BoundedLeastSquaresProblem p;
  p.a = lasyn::testing_support::correlated_shapes(kRows, kCols, rng);
  p.r = lasyn::testing_support::ridge_and_pairs(kCols, 1e-3, 0.05);
  p.mu = terms == 1 ? 0.005 : 0;
  p.tau = terms == 1 ? 0.05 : 0;
  p.lo = VectorXd::Zero(kCols);
  p.hi = VectorXd::Ones(kCols);
  Sequence s{BoundedLeastSquares(p), {}};
  const lasyn::Rng weights(54);
  for (int t = 0; t < kFrames; ++t) {
    s.b.push_back(lasyn::testing_support::observe(
        p.a, lasyn::testing_support::sequence_weights(kCols, t, weights), 0.01, rng));
  }
  return made.emplace(terms, std::move(s)).first->second;
}

// Frame indices 0, 1, ..., kFrames - 1, kFrames - 1, ..., 0, 0, 1, ...
int frame_at(long step) {
  const long t = step % (2 * kFrames);
  return static_cast<int>(t < kFrames ? t : 2 * kFrames - 1 - t);
}

void run(benchmark::State& state, bool warm) {
  const Sequence& s = sequence(static_cast<int>(state.range(0)));
  VectorXd x = VectorXd::Zero(kCols);
  long step = 0, solves = 0, unconverged = 0;
  for (auto _ : state) {
    const VectorXd& b = s.b[frame_at(step++)];
    const BoundedLeastSquaresResult r = warm ? s.solver.solve(b, x, x) : s.solver.solve(b, x);
    solves += r.iterations;
    unconverged += r.converged ? 0 : 1;
    x = r.x;
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["solves_per_frame"] = static_cast<double>(solves) / static_cast<double>(step);
  state.counters["unconverged"] = static_cast<double>(unconverged);
}

void BM_Cold(benchmark::State& state) { run(state, false); }
void BM_Warm(benchmark::State& state) { run(state, true); }

BENCHMARK(BM_Cold)->ArgName("l1_temporal")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Warm)->ArgName("l1_temporal")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  lasyn::bench::PerIterationReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  lasyn::bench::MarkdownTable table(
      {"terms", "start", "µs / frame", "CPU µs / frame", "face solves / frame"});
  for (const int terms : {0, 1}) {
    const char* name = terms == 0 ? "ridge + pairs" : "ridge + pairs + L1 (mu 0.005) + tau 0.05";
    for (const char* start : {"Cold", "Warm"}) {
      const lasyn::bench::PerIterationReporter::Figures f =
          reporter.figures(fmt::format("BM_{}/l1_temporal:{}", start, terms));
      std::printf("%s, %s start: %.1f us/frame (%.1f us CPU), %.2f face solves/frame\n", name,
                  start, 1e6 * f.seconds, 1e6 * f.cpu_seconds, f.counter("solves_per_frame"));
      table.row({name, start, fmt::format("{:.1f}", 1e6 * f.seconds),
                 fmt::format("{:.1f}", 1e6 * f.cpu_seconds),
                 fmt::format("{:.2f}", f.counter("solves_per_frame"))});
    }
  }
  lasyn::bench::write_markdown_section(
      "## bounded_least_squares_bench: expression weights per frame\n\n" +
      fmt::format("m = {}, n = {}, correlated columns, weights in [0, 1], {} frames of a 100 Hz "
                  "sequence walked back and forth; one thread.\n\n",
                  kRows, kCols, kFrames) +
      table.str());
  benchmark::Shutdown();
  return 0;
}
