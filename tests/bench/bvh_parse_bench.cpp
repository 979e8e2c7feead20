// Parsing speed of parse_bvh against assimp's BVH importer on the same CMU file, both from
// memory. Prints MB/s for each and, at the end, how many times longer assimp takes; writes them
// for tests/bench/RESULTS.md (bench_markdown.hpp).

#include <assimp/config.h>
#include <assimp/scene.h>
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <assimp/Importer.hpp>
#include <cstdio>
#include <map>
#include <string>

#include "bench_markdown.hpp"
#include "core/files.hpp"
#include "formats/bvh.hpp"

namespace {

const char* const kFile = "/usr/share/assimp/models/BVH/01_03.bvh";

const std::string& file_text() {
  static const std::string text = lasyn::read_file(kFile);
  return text;
}

void BM_LasynParseBvh(benchmark::State& state) {
  const std::string& text = file_text();
  for (auto _ : state) {
    lasyn::Bvh bvh = lasyn::parse_bvh(text, kFile);
    benchmark::DoNotOptimize(bvh.motion.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

void BM_AssimpImportBvh(benchmark::State& state) {
  const std::string& text = file_text();
  for (auto _ : state) {
    Assimp::Importer importer;
    // Only the import itself: no post-processing and no skeleton mesh, which lasyn does not build.
    importer.SetPropertyInteger(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, 1);
    const aiScene* scene = importer.ReadFileFromMemory(text.data(), text.size(), 0, "bvh");
    if (scene == nullptr) {
      state.SkipWithError(importer.GetErrorString());
      break;
    }
    benchmark::DoNotOptimize(scene->mAnimations);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
}

BENCHMARK(BM_LasynParseBvh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AssimpImportBvh)->Unit(benchmark::kMillisecond);

// Remembers the wall-clock and CPU seconds per iteration of each benchmark so that main can
// compare them; on a busy machine the CPU times are the steadier figure.
class TimingReporter : public benchmark::ConsoleReporter {
 public:
  struct Seconds {
    double real = 0;
    double cpu = 0;
  };

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      if (run.run_type == Run::RT_Iteration && run.iterations > 0) {
        const auto iterations = static_cast<double>(run.iterations);
        seconds_[run.benchmark_name()] = {run.real_accumulated_time / iterations,
                                          run.cpu_accumulated_time / iterations};
      }
    }
  }
  const std::map<std::string, Seconds>& seconds() const { return seconds_; }

 private:
  std::map<std::string, Seconds> seconds_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  std::printf("%s: %zu bytes\n", kFile, file_text().size());
  TimingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto& seconds = reporter.seconds();
  const auto lasyn = seconds.find("BM_LasynParseBvh");
  const auto assimp = seconds.find("BM_AssimpImportBvh");
  if (lasyn != seconds.end() && assimp != seconds.end()) {
    std::printf("assimp time / parse_bvh time: %.2f (wall clock), %.2f (CPU)\n",
                assimp->second.real / lasyn->second.real, assimp->second.cpu / lasyn->second.cpu);
    const double megabytes = static_cast<double>(file_text().size()) / 1e6;
    lasyn::bench::MarkdownTable table({"parser", "ms per file (CPU)", "MB/s (CPU)"});
    table.row({"lasyn `parse_bvh`", fmt::format("{:.2f}", 1e3 * lasyn->second.cpu),
               fmt::format("{:.0f}", megabytes / lasyn->second.cpu)});
    table.row({"assimp's BVH importer", fmt::format("{:.2f}", 1e3 * assimp->second.cpu),
               fmt::format("{:.0f}", megabytes / assimp->second.cpu)});
    lasyn::bench::write_markdown_section(
        "## bvh_parse_bench: BVH parsing against assimp\n\n" +
        fmt::format("`{}` ({} bytes) parsed from memory, one thread; assimp takes {:.2f} times as "
                    "long (CPU time; {:.2f} wall-clock).\n\n",
                    kFile, file_text().size(), assimp->second.cpu / lasyn->second.cpu,
                    assimp->second.real / lasyn->second.real) +
        table.str());
  }
  benchmark::Shutdown();
  return 0;
}
