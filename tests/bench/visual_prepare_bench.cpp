// The visual half of `lasyn prepare` on the full demo corpus (251 utterances, about 290,000
// frames of 99 dimensions), on one thread and on two: the whole stage and its phases (reading
// the BVH files, PCA, GMM, writing). Set LASYN_BENCH_CORPUS to an existing corpus to skip
// generating one.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "bench_corpus.hpp"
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

void BM_PrepareVisual(benchmark::State& state) {
  lasyn::VisualPrepareOptions options;
  options.threads = static_cast<unsigned>(state.range(0));
  lasyn::VisualPrepareResult r;
  for (auto _ : state)
    r = lasyn::prepare_visual(lasyn::WorkLayout::of_work(corpus(), scratch() / "work"), options);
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

}  // namespace

BENCHMARK_MAIN();
