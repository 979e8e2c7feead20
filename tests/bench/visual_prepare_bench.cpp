// The visual half of `lasyn prepare` on the full demo corpus (251 utterances, about 290,000
// frames of 99 dimensions), on one thread and on two: the whole stage and its phases (reading
// the BVH files, PCA, GMM, writing). Set LASYN_BENCH_CORPUS to an existing corpus to skip
// generating one. Its figures go to tests/bench/RESULTS.md (bench_markdown.hpp).

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "bench_corpus.hpp"
#include "bench_markdown.hpp"
#include "prepare/visual_prepare.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& scratch() {
  static const fs::path dir = fs::temp_directory_path() / "lasyn_visual_prepare_bench";
  return dir;
}

const fs::path& corpus() {
  static const fs::path dir = lasyn::bench_corpus(scratch());
  return dir;
}

// Per thread count: the wall-clock seconds of one whole preparation and the last run's result.
struct Measured {
  double seconds = 0;
  lasyn::VisualPrepareResult result;
};

std::map<unsigned, Measured>& measured() {
  static std::map<unsigned, Measured> by_threads;
  return by_threads;
}

void BM_PrepareVisual(benchmark::State& state) {
  lasyn::VisualPrepareOptions options;
  options.threads = static_cast<unsigned>(state.range(0));
  lasyn::VisualPrepareResult r;
  double seconds = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    r = lasyn::prepare_visual(lasyn::WorkLayout::of_work(corpus(), scratch() / "work"), options);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  measured()[options.threads] = {seconds / static_cast<double>(state.iterations()), r};
  state.counters["frames"] = static_cast<double>(r.frames);
  state.counters["reading_s"] = r.seconds_reading;
  state.counters["pca_s"] = r.seconds_pca;
  state.counters["gmm_s"] = r.seconds_gmm;
  state.counters["writing_s"] = r.seconds_writing;
  state.counters["em_iterations"] = static_cast<double>(r.gmm_log_likelihood.size() - 1);
  state.counters["restarts"] = static_cast<double>(r.restart_log_likelihoods.size());
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(r.frames), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_PrepareVisual)->Arg(1)->Arg(2)->Iterations(2)->Unit(benchmark::kSecond)->UseRealTime();

void write_results() {
  const auto& runs = measured();
  if (runs.empty()) return;
  const lasyn::VisualPrepareResult& any = runs.begin()->second.result;
  lasyn::bench::MarkdownTable table({"threads", "whole stage s", "reading s", "PCA s", "GMM s",
                                     "writing s", "frames/s, whole stage"});
  for (const auto& [threads, m] : runs) {
    const lasyn::VisualPrepareResult& r = m.result;
    table.row({fmt::format("{}", threads), fmt::format("{:.2f}", m.seconds),
               fmt::format("{:.2f}", r.seconds_reading), fmt::format("{:.2f}", r.seconds_pca),
               fmt::format("{:.2f}", r.seconds_gmm), fmt::format("{:.2f}", r.seconds_writing),
               fmt::format("{:.0f}", static_cast<double>(r.frames) / m.seconds)});
  }
  std::string text =
      "## visual_prepare_bench: the visual half of `lasyn prepare`\n\n" +
      fmt::format(
          "`prepare_visual` on {}: {} frames in {} utterances. Reading the BVH "
          "files, PCA, GMM ({} restarts, {} EM iterations of the winner on all frames), "
          "writing; wall-clock seconds, the whole stage's the mean of the iterations, the phases' "
          "those of the last.\n\n",
          lasyn::bench_corpus_name(), any.frames, any.utterances.size(),
          any.restart_log_likelihoods.size(), any.gmm_log_likelihood.size() - 1) +
      table.str();
  lasyn::bench::write_markdown_section(text);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  write_results();
  benchmark::Shutdown();
  return 0;
}
