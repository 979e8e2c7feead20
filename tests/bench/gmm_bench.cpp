// The visual analysis of `lasyn prepare` at corpus scale: Pca::fit and reconstruction_rmse on
// 290,000 x 99 rows, and EM for 3 full-covariance components on 290,000 x 4 scores, each on
// one and two threads. At the end it prints the time of one EM iteration (the difference
// between fits of kLongFit and 0 EM iterations, which share the same initialisation) and the
// one-thread / two-thread ratios, and writes them for tests/bench/RESULTS.md (bench_markdown.hpp).
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>

#include "bench_markdown.hpp"
#include "core/rng.hpp"
#include "synth/gmm.hpp"
#include "synth/pca.hpp"

namespace {

constexpr int kFrames = 290000;
constexpr int kMarkerDims = 99;
constexpr int kLongFit = 20;

// Marker-like rows: ten latent factors of decreasing spread mixed into 99 coordinates, plus
// a little independent noise, so the covariance has a realistic decaying spectrum.
const Eigen::MatrixXd& marker_rows() {
  static const Eigen::MatrixXd rows = [] {
    lasyn::Rng rng(1);
    constexpr int factors = 10;
    Eigen::MatrixXd mixing(factors, kMarkerDims);
    for (Eigen::Index i = 0; i < mixing.size(); ++i) mixing(i) = rng.normal();
    Eigen::MatrixXd latent(kFrames, factors);
    for (int j = 0; j < factors; ++j) {
      for (int i = 0; i < kFrames; ++i) latent(i, j) = rng.normal(0, 1.0 / (1 + j));
    }
    Eigen::MatrixXd data = latent * mixing;
    for (Eigen::Index i = 0; i < data.size(); ++i) data(i) += rng.normal(0, 0.01);
    return data;
  }();
  return rows;
}

// Scores from three overlapping 4-D Gaussians.
const Eigen::MatrixXd& score_rows() {
  static const Eigen::MatrixXd rows = [] {
    lasyn::Rng rng(2);
    const double weights[3] = {0.5, 0.3, 0.2};
    Eigen::MatrixXd data(kFrames, 4);
    for (int i = 0; i < kFrames; ++i) {
      const double u = rng.uniform();
      const int c = u < weights[0] ? 0 : (u < weights[0] + weights[1] ? 1 : 2);
      for (int j = 0; j < 4; ++j) data(i, j) = rng.normal(2.0 * c * (j % 2 == 0), 1.0 + 0.3 * c);
    }
    return data;
  }();
  return rows;
}

void BM_PcaFit(benchmark::State& state) {
  const Eigen::MatrixXd& data = marker_rows();
  for (auto _ : state) {
    const lasyn::Pca pca = lasyn::Pca::fit(data, static_cast<unsigned>(state.range(0)));
    benchmark::DoNotOptimize(pca.eigenvalues().data());
  }
}

void BM_ReconstructionRmse15(benchmark::State& state) {
  const Eigen::MatrixXd& data = marker_rows();
  const lasyn::Pca pca = lasyn::Pca::fit(data);
  for (auto _ : state) {
    const Eigen::VectorXd rmse =
        lasyn::reconstruction_rmse(pca, data, 15, static_cast<unsigned>(state.range(0)));
    benchmark::DoNotOptimize(rmse.data());
  }
}

// One restart of 10 Lloyd iterations then range(1) EM iterations, never stopping early.
void BM_FitGmm(benchmark::State& state) {
  lasyn::GmmOptions options;
  options.restarts = 1;
  options.max_iterations = static_cast<int>(state.range(1));
  options.tolerance = -std::numeric_limits<double>::infinity();
  options.threads = static_cast<unsigned>(state.range(0));
  for (auto _ : state) {
    const lasyn::GmmFit fit = lasyn::fit_gmm(score_rows(), options);
    benchmark::DoNotOptimize(fit.log_likelihood.data());
  }
}

BENCHMARK(BM_PcaFit)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReconstructionRmse15)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FitGmm)
    ->ArgNames({"threads", "em_iterations"})
    ->ArgsProduct({{1, 2}, {0, kLongFit}})
    ->Unit(benchmark::kMillisecond);

// Remembers the wall-clock seconds per iteration of each benchmark, the median when it is run
// with --benchmark_repetitions.
class TimingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if ((run.run_type == Run::RT_Iteration || median) && run.iterations > 0) {
        const double seconds = run.real_accumulated_time / static_cast<double>(run.iterations);
        (median ? medians_ : seconds_)[run.run_name.str()] = seconds;
      }
    }
  }
  double seconds(const std::string& name) const {
    for (const auto* map : {&medians_, &seconds_}) {
      const auto found = map->find(name);
      if (found != map->end()) return found->second;
    }
    return NAN;
  }

 private:
  std::map<std::string, double> seconds_, medians_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::printf("building %d x %d marker rows and %d x 4 scores...\n", kFrames, kMarkerDims, kFrames);
  marker_rows();
  score_rows();
  TimingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto em_iteration = [&](int threads) {
    const std::string prefix = "BM_FitGmm/threads:" + std::to_string(threads) + "/em_iterations:";
    return (reporter.seconds(prefix + std::to_string(kLongFit)) - reporter.seconds(prefix + "0")) /
           kLongFit;
  };
  const double pca1 = reporter.seconds("BM_PcaFit/threads:1");
  const double pca2 = reporter.seconds("BM_PcaFit/threads:2");
  std::printf("Pca::fit: %.1f ms on 1 thread, %.1f ms on 2 (ratio %.2f)\n", 1e3 * pca1, 1e3 * pca2,
              pca1 / pca2);
  std::printf("one EM iteration: %.2f ms on 1 thread, %.2f ms on 2 (ratio %.2f)\n",
              1e3 * em_iteration(1), 1e3 * em_iteration(2), em_iteration(1) / em_iteration(2));
  const double rmse1 = reporter.seconds("BM_ReconstructionRmse15/threads:1");
  const double rmse2 = reporter.seconds("BM_ReconstructionRmse15/threads:2");
  lasyn::bench::MarkdownTable table({"step", "1 thread ms", "2 threads ms", "1 / 2 ratio"});
  const auto add = [&](const char* step, double one, double two) {
    table.row({step, fmt::format("{:.1f}", 1e3 * one), fmt::format("{:.1f}", 1e3 * two),
               fmt::format("{:.2f}", one / two)});
  };
  add("`Pca::fit`, 290,000 x 99", pca1, pca2);
  add("`reconstruction_rmse`, k = 1..15", rmse1, rmse2);
  add("one EM iteration, 3 full-covariance components, 290,000 x 4", em_iteration(1),
      em_iteration(2));
  lasyn::bench::write_markdown_section(
      "## gmm_bench: PCA and GMM at corpus scale\n\n" +
      fmt::format("{} synthetic rows shaped like the visual data (99 marker coordinates from ten "
                  "latent factors; 4-D scores from three overlapping Gaussians); one EM "
                  "iteration is the difference between fits of {} and 0 iterations over {}.\n\n",
                  kFrames, kLongFit, kLongFit) +
      table.str());
  benchmark::Shutdown();
  return 0;
}
