#include "cli/prepare_command.hpp"

#include <cstdio>
#include <memory>

#include "pipeline/visual_prepare.hpp"

namespace lasyn {
namespace {

struct PrepareArguments {
  std::string corpus, work, dump;
  double variance_target = 0;
  VisualPrepareOptions visual;
};

void run_prepare(const PrepareArguments& a) {
  VisualPrepareOptions options = a.visual;
  if (a.variance_target > 0) options.variance_target = a.variance_target;
  if (!a.dump.empty()) options.dump_dir = a.dump;
  const VisualPrepareResult result = prepare_visual(a.corpus, a.work, options);
  for (const std::string& warning : result.warnings) {
    std::fprintf(stderr, "lasyn: warning: %s\n", warning.c_str());
  }
  std::fputs(format_visual_prepare_report(result).c_str(), stdout);
}

}  // namespace

void add_prepare_command(CLI::App& app) {
  auto args = std::make_shared<PrepareArguments>();
  CLI::App* prepare = app.add_subcommand(
      "prepare", "Analyse a corpus into training data: visual transcriptions and features");
  prepare->add_option("--corpus", args->corpus, "Corpus directory (holding corpus.json)")
      ->required();
  prepare->add_option("--work", args->work, "Work directory to write visual/ into")->required();
  prepare->add_option("--components", args->visual.components, "PCA components to keep")
      ->capture_default_str()
      ->check(CLI::Range(1, 99));
  prepare
      ->add_option("--variance", args->variance_target,
                   "Keep the fewest PCA components explaining this fraction of the variance "
                   "(overrides --components)")
      ->check(CLI::Range(0.0, 1.0));
  prepare
      ->add_option("--min-segment", args->visual.min_segment_seconds,
                   "Shortest segment in the visual transcriptions, seconds")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  prepare->add_option("--restarts", args->visual.gmm_restarts, "GMM initialisations (k-means++)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  prepare->add_option("--seed", args->visual.seed, "Random seed of the GMM initialisations")
      ->capture_default_str();
  prepare->add_option("--threads", args->visual.threads, "Worker threads (0: one per core)")
      ->capture_default_str();
  prepare->add_option("--dump", args->dump,
                      "Also write the PCA input (deformations.npy), the GMM input "
                      "(features.npy) and their row index (frames.csv) to this directory");
  prepare->callback([args] { run_prepare(*args); });
}

}  // namespace lasyn
