#include "cli/run_command.hpp"

#include <fmt/format.h>

#include <memory>

#include "cli/render_flags.hpp"
#include "cli/threads_flag.hpp"
#include "core/parallel.hpp"
#include "run/run_pipeline.hpp"

namespace lasyn {
namespace {

struct RunArguments {
  RunOptions options;
  std::string corpus;
  int utterances = 0;
  int grids = -1;
  unsigned threads = 0;
};

void run(RunArguments& a) {
  if (!a.corpus.empty()) {
    if (a.utterances > 0)
      throw CLI::ValidationError("--utterances", "sizes the demo corpus; not with --corpus");
    a.options.corpus = a.corpus;
  }
  if (a.utterances > 0) a.options.utterances = a.utterances;
  if (a.grids >= 0) a.options.grids = static_cast<std::size_t>(a.grids);
  const ThreadLimit limit(a.threads);
  double total = 0;
  std::string summary;
  for (const StageTiming& stage : run_pipeline(a.options)) {
    total += stage.seconds;
    summary += fmt::format("  {:<15} {}\n", stage.name,
                           stage.skipped ? "up to date" : fmt::format("{:.1f} s", stage.seconds));
  }
  fmt::print("stages:\n{}  {:<15} {:.1f} min\n", summary, "in all", total / 60);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArguments>();
  RunOptions& o = args->options;
  CLI::App* run_app = app.add_subcommand(
      "run",
      "The whole study: corpus, prepare, train, synth, stimuli, grids and report.html, "
      "skipping stages that are up to date");
  run_app->add_option("--corpus", args->corpus,
                      "Corpus directory (default: generate the demo corpus into OUT/corpus)");
  run_app->add_option("--out", o.out, "Output directory")->capture_default_str();
  run_app
      ->add_option("--utterances", args->utterances,
                   fmt::format("Laughs in the demo corpus (default {}, --quick {}; 251: full "
                               "size)",
                               kDefaultRunUtterances, kQuickRunUtterances))
      ->check(CLI::Range(1, 100000));
  run_app->add_flag("--quick", o.quick,
                    "Tiny renders (64x48, 1 spp, 10 fps) and two grids: every stage in minutes");
  run_app->add_flag("--full-size", o.full_size,
                    "Render at the scene's size (default: half its width and height, a preview)");
  run_app->add_option("--grids", args->grids, "Laughs to make grids of (default: all)")
      ->check(CLI::Range(0, 100000));
  run_app->add_option("--scene", o.scene,
                      "Scene file (default: the built-in scene, as scenes/default.json)");
  run_app->add_flag(
      "--study", o.study,
      "Go on to make a perception study of the stimuli in OUT/study (lasyn study init)");
  run_app->add_option("--study-design", o.study_design,
                      "The study's design (default: the paper's)");
  run_app
      ->add_option("--simulated-participants", o.simulated_participants,
                   "End with a study taken by N simulated raters (OUT/simulated-study, apart "
                   "from the real one) and its analysis, shown in the report as simulated")
      ->check(CLI::Range(0, 100000));
  add_render_overrides(*run_app, o.overrides);
  add_threads_option(*run_app, args->threads);
  run_app->callback([args] { run(*args); });
}

}  // namespace lasyn
