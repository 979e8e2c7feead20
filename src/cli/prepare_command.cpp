#include "cli/prepare_command.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "cli/threads_flag.hpp"
#include "prepare/audio_prepare.hpp"
#include "prepare/visual_prepare.hpp"

namespace lasyn {
namespace {

struct PrepareArguments {
  std::string corpus, work, dump, modality = "both", spectrum = "cheaptrick";
  double variance_target = 0;
  unsigned threads = 0;
  VisualPrepareOptions visual;
  AudioPrepareOptions audio;
};

void run_visual(const PrepareArguments& a) {
  VisualPrepareOptions options = a.visual;
  options.threads = a.threads;
  if (a.variance_target > 0) options.variance_target = a.variance_target;
  if (!a.dump.empty()) options.dump_dir = a.dump;
  const VisualPrepareResult result = prepare_visual(WorkLayout::of_work(a.corpus, a.work), options);
  for (const std::string& warning : result.warnings) {
    fmt::print(stderr, "lasyn: warning: {}\n", warning);
  }
  std::fputs(format_visual_prepare_summary(result).c_str(), stdout);
}

void run_audio(const PrepareArguments& a) {
  AudioPrepareOptions options = a.audio;
  options.threads = a.threads;
  options.features.spectrum = spectrum_method_from_name(a.spectrum);
  const AudioPrepareResult result = prepare_audio(WorkLayout::of_work(a.corpus, a.work), options);
  std::fputs(format_audio_prepare_summary(result).c_str(), stdout);
}

void add_visual_options(CLI::App& prepare, PrepareArguments& a) {
  prepare.add_option("--components", a.visual.components, "PCA components to keep")
      ->capture_default_str()
      ->check(CLI::Range(1, 99));
  prepare
      .add_option("--variance", a.variance_target,
                  "Keep the fewest PCA components explaining this fraction of the variance "
                  "(overrides --components)")
      ->check(CLI::Range(0.0, 1.0));
  prepare
      .add_option("--min-segment", a.visual.min_segment_seconds,
                  "Shortest segment in the visual transcriptions, seconds")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
  prepare.add_option("--restarts", a.visual.gmm_restarts, "GMM initialisations (k-means++)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  prepare.add_option("--seed", a.visual.seed, "Random seed of the GMM initialisations")
      ->capture_default_str();
  prepare.add_option("--dump", a.dump,
                     "Also write the PCA input (deformations.npy), the GMM input "
                     "(features.npy) and their row index (frames.csv) to this directory");
}

void add_audio_options(CLI::App& prepare, PrepareArguments& a) {
  AudioFeatureOptions& f = a.audio.features;
  prepare
      .add_option("--spectrum", a.spectrum,
                  "Spectral envelope: cheaptrick (pitch-adaptive) or mcep (SPTK's on 25 ms "
                  "Blackman frames)")
      ->capture_default_str()
      ->check(CLI::IsMember({"cheaptrick", "mcep"}));
  prepare.add_option("--order", f.order, "Mel-cepstral order (order + 1 coefficients)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  prepare
      .add_option("--alpha", f.alpha,
                  "All-pass constant of the mel-cepstra (default: 0.42 at 16 kHz, 0.55 at 48 kHz)")
      ->check(CLI::Range(-0.99, 0.99));
  prepare.add_option("--f0-min", f.f0.min_f0, "Lowest F0 searched, Hz")
      ->capture_default_str()
      ->check(CLI::Range(20.0, 2000.0));
  prepare.add_option("--f0-max", f.f0.max_f0, "Highest F0 searched, Hz")
      ->capture_default_str()
      ->check(CLI::Range(20.0, 4000.0));
  prepare
      .add_option("--min-pause", a.audio.min_pause_seconds,
                  "Shortest silence that separates two bouts in the audio contexts, seconds")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10.0));
}

}  // namespace

void add_prepare_command(CLI::App& app) {
  auto args = std::make_shared<PrepareArguments>();
  CLI::App* prepare = app.add_subcommand(
      "prepare",
      "Analyse a corpus into training data: visual transcriptions and features, audio features");
  prepare->add_option("--corpus", args->corpus, "Corpus directory (holding corpus.json)")
      ->required();
  prepare->add_option("--work", args->work, "Work directory to write visual/ and audio/ into")
      ->required();
  prepare->add_option("--modality", args->modality, "What to prepare: visual, audio or both")
      ->capture_default_str()
      ->check(CLI::IsMember({"visual", "audio", "both"}));
  add_threads_option(*prepare, args->threads);
  add_visual_options(*prepare, *args);
  add_audio_options(*prepare, *args);
  prepare->callback([args] {
    if (args->modality != "audio") run_visual(*args);
    if (args->modality != "visual") run_audio(*args);
  });
}

}  // namespace lasyn
