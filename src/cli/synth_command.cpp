#include "cli/synth_command.hpp"

#include <cstdio>
#include <memory>

#include "synthesis/audio_synthesis.hpp"
#include "synthesis/visual_synthesis.hpp"

namespace lasyn {
namespace {

struct SynthArguments {
  std::string work, out, corpus, modality = "visual", vocoder = "dsm";
  std::vector<std::string> utterances;
  bool all = false, no_gv = false, parameters = false;
  unsigned threads = 0;
  double max_voiced_frequency = 4000;
  std::uint64_t seed = 1;
};

// The corpus is there only when the originals are to be scored.
WorkLayout layout(const SynthArguments& a) {
  WorkLayout layout;
  layout.corpus = a.corpus;
  layout.work = a.work;
  layout.synth_visual = layout.synth_audio = a.out;
  return layout;
}

void run_visual(const SynthArguments& a) {
  VisualSynthesisOptions options;
  options.utterances = a.utterances;
  options.use_gv = !a.no_gv;
  options.threads = a.threads;
  const VisualSynthesisResult result = synthesize_visual(layout(a), options);
  std::fputs(format_visual_synthesis_summary(result).c_str(), stdout);
}

std::vector<Excitation> excitations(const std::string& vocoder) {
  if (vocoder == "both") return {Excitation::Pulse, Excitation::Dsm};
  return {vocoder == "pulse" ? Excitation::Pulse : Excitation::Dsm};
}

void run_audio(const SynthArguments& a) {
  AudioSynthesisOptions options;
  options.utterances = a.utterances;
  options.excitations = excitations(a.vocoder);
  options.use_gv = !a.no_gv;
  options.threads = a.threads;
  options.max_voiced_frequency = a.max_voiced_frequency;
  options.seed = a.seed;
  options.write_parameters = a.parameters;
  const AudioSynthesisResult result = synthesize_audio(layout(a), options);
  std::fputs(format_audio_synthesis_summary(result).c_str(), stdout);
}

}  // namespace

void add_synth_command(CLI::App& app) {
  auto args = std::make_shared<SynthArguments>();
  CLI::App* synth = app.add_subcommand(
      "synth",
      "Synthesize facial motion (BVH) or laughter audio (WAV) from a trained voice, durations "
      "forced");
  synth->add_option("--work", args->work, "Work directory holding <modality>/voice")->required();
  synth->add_option("--out", args->out, "Directory to write NAME.bvh or NAME.wav into")->required();
  synth->add_option("--modality", args->modality, "visual or audio")
      ->capture_default_str()
      ->check(CLI::IsMember({"visual", "audio"}));
  auto* one = synth->add_option("--utterance", args->utterances, "Utterance(s) to synthesize");
  auto* all = synth->add_flag("--all", args->all, "Synthesize every transcribed utterance");
  one->excludes(all);
  all->excludes(one);
  synth->add_option("--corpus", args->corpus,
                    "Corpus directory: score against the originals (scores.csv)");
  synth->add_flag("--no-gv", args->no_gv, "Generate without global variance");
  synth
      ->add_option("--vocoder", args->vocoder,
                   "Audio excitation: dsm, pulse (HTS's pulse/noise) or both (into OUT/dsm and "
                   "OUT/pulse)")
      ->capture_default_str()
      ->check(CLI::IsMember({"dsm", "pulse", "both"}));
  synth
      ->add_option("--max-voiced-frequency", args->max_voiced_frequency,
                   "Audio: DSM's maximum voiced frequency, Hz (also where buzziness is measured)")
      ->capture_default_str()
      ->check(CLI::Range(500.0, 24000.0));
  synth->add_flag("--parameters", args->parameters,
                  "Audio: also write the generated NAME.mcp and NAME.lf0 (as hts_engine -om, -of)");
  synth->add_option("--seed", args->seed, "Audio: seed of the excitation noise")
      ->capture_default_str();
  synth->add_option("--threads", args->threads, "Worker threads (0: one per core)")
      ->capture_default_str();
  synth->callback([args, one, all] {
    if (one->count() == 0 && all->count() == 0)
      throw CLI::ValidationError("synth", "give --utterance NAME or --all");
    if (args->modality == "audio")
      run_audio(*args);
    else
      run_visual(*args);
  });
}

}  // namespace lasyn
