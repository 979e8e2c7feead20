#include "cli/synth_command.hpp"

#include <cstdio>
#include <memory>

#include "core/files.hpp"
#include "pipeline/visual_synthesis.hpp"

namespace lasyn {
namespace {

struct SynthArguments {
  std::string work, out, corpus;
  std::vector<std::string> utterances;
  bool all = false, no_gv = false;
  VisualSynthesisOptions options;
};

void run_synth(const SynthArguments& a) {
  VisualSynthesisOptions options = a.options;
  options.utterances = a.utterances;
  options.use_gv = !a.no_gv;
  if (!a.corpus.empty()) options.corpus = a.corpus;
  const VisualSynthesisResult result = synthesize_visual(a.work, a.out, options);
  if (!result.scores.empty())
    write_file(std::filesystem::path(a.out) / "scores.csv", visual_synthesis_scores_csv(result));
  std::fputs(format_visual_synthesis_report(result).c_str(), stdout);
}

}  // namespace

void add_synth_command(CLI::App& app) {
  auto args = std::make_shared<SynthArguments>();
  CLI::App* synth = app.add_subcommand(
      "synth", "Synthesize facial motion (BVH) from the trained visual voice, durations forced");
  synth->add_option("--work", args->work, "Work directory holding visual/voice")->required();
  synth->add_option("--out", args->out, "Directory to write NAME.bvh into")->required();
  auto* one = synth->add_option("--utterance", args->utterances, "Utterance(s) to synthesize");
  auto* all = synth->add_flag("--all", args->all, "Synthesize every transcribed utterance");
  one->excludes(all);
  all->excludes(one);
  synth->add_option("--corpus", args->corpus,
                    "Corpus directory: score against the original motion (scores.csv)");
  synth->add_flag("--no-gv", args->no_gv, "Generate without global variance");
  synth->add_option("--threads", args->options.threads, "Worker threads (0: one per core)")
      ->capture_default_str();
  synth->callback([args, one, all] {
    if (one->count() == 0 && all->count() == 0)
      throw CLI::ValidationError("synth", "give --utterance NAME or --all");
    run_synth(*args);
  });
}

}  // namespace lasyn
