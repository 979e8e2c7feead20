#include "run/run_pipeline.hpp"

#include <fmt/format.h>

#include "analysis/study_simulation.hpp"
#include "core/console.hpp"
#include "core/files.hpp"
#include "core/sha256.hpp"
#include "core/stopwatch.hpp"
#include "corpus/demo/demo_corpus.hpp"
#include "corpus/stats/corpus_stats.hpp"
#include "formats/corpus_manifest.hpp"
#include "formats/stimulus_manifest.hpp"
#include "prepare/audio_prepare.hpp"
#include "prepare/visual_prepare.hpp"
#include "report/perception_analysis.hpp"
#include "report/run_report.hpp"
#include "stimuli/comparison_grid.hpp"
#include "stimuli/stimulus_batch.hpp"
#include "study/study_init.hpp"
#include "study/study_schema.hpp"
#include "synthesis/audio_synthesis.hpp"
#include "synthesis/visual_synthesis.hpp"
#include "train/voice_training.hpp"

namespace lasyn {
namespace fs = std::filesystem;

namespace {

// A given corpus is as current as its files' contents.
std::string given_corpus_key(const fs::path& corpus) {
  const CorpusManifest manifest = read_corpus_manifest(corpus);
  Sha256 hash;
  hash.update(read_file(corpus / kCorpusManifestName));
  for (const CorpusUtterance& u : manifest.utterances) {
    for (const std::string& file : {u.bvh, u.wav, u.lab}) hash.update(sha256_file(corpus / file));
  }
  return hash.hex_digest();
}

void make_corpus(const RunOptions& o, const WorkLayout& p) {
  if (!o.corpus) {
    DemoCorpusOptions demo;
    demo.utterances = o.utterances.value_or(o.quick ? kQuickRunUtterances : kDefaultRunUtterances);
    const CorpusManifest manifest = write_demo_corpus(p.corpus, demo);
    console().print(
        fmt::format("wrote {} utterances to {}\n", manifest.utterances.size(), p.corpus.string()));
  }
  const CorpusStats stats = compute_corpus_stats(p, CorpusStatsOptions{});
  console().print(format_corpus_stats_summary(stats));
  write_corpus_stats(p.corpus_stats(), summarize_corpus_stats(stats));
}

void prepare(const WorkLayout& p) {
  const VisualPrepareResult visual = prepare_visual(p, VisualPrepareOptions{});
  for (const std::string& warning : visual.warnings) console().note("lasyn: warning: " + warning);
  console().print(format_visual_prepare_summary(visual));
  const AudioPrepareResult audio = prepare_audio(p, AudioPrepareOptions{});
  console().print(format_audio_prepare_summary(audio));
}

void train(const WorkLayout& p) {
  for (const char* modality : {"visual", "audio"}) {
    VoiceTrainingOptions options;
    options.modality = modality;
    options.training.progress = [](const std::string& line) { console().note(line); };
    console().print(format_voice_training_summary(train_modality(p, options)));
  }
}

void synthesize(const WorkLayout& p) {
  const VisualSynthesisResult motion = synthesize_visual(p, VisualSynthesisOptions{});
  console().print(format_visual_synthesis_summary(motion));
  const AudioSynthesisResult laughter = synthesize_audio(p, AudioSynthesisOptions{});
  console().print(format_audio_synthesis_summary(laughter));
}

RenderOverrides render_overrides(const RunOptions& o) {
  RenderOverrides r = o.overrides;
  if (o.quick) {
    r.width = r.width.value_or(64);
    r.height = r.height.value_or(48);
    r.spp = r.spp.value_or(1);
    r.fps = r.fps.value_or(10);
  } else if (!o.full_size) {
    const SceneRender& scene = load_scene(o.scene, {}).render;
    r.width = r.width.value_or(scene.width / 4 * 2);
    r.height = r.height.value_or(scene.height / 4 * 2);
  }
  return r;
}

std::string render_description(const RunOptions& o) {
  const SceneRender r = load_scene(o.scene, render_overrides(o)).render;
  return fmt::format("{} x {}, {} spp, {} fps{}", r.width, r.height, r.spp, r.fps,
                     o.quick       ? " (--quick)"
                     : o.full_size ? ""
                                   : " (half the scene's size)");
}

StimuliResult make_run_stimuli(const RunOptions& o, const WorkLayout& p) {
  StimuliOptions s;
  s.scene = o.scene;
  s.overrides = render_overrides(o);
  const StimuliResult result = make_stimuli(p, s);
  console().print(format_stimuli_summary(result));
  return result;
}

// One grid per laugh of the manifest (the first `limit`), remade when its stimuli changed.
bool make_grids(const RunOptions& o, const WorkLayout& p) {
  std::map<std::string, std::string> keys;  // utterance -> its four videos' hashes
  std::vector<std::string> order;
  for (const StimulusRecord& video : read_stimulus_manifest(p.stimuli_manifest()).videos) {
    if (!keys.count(video.utterance)) order.push_back(video.utterance);
    keys[video.utterance] += video.sha256 + "\n";
  }
  const std::size_t limit = o.grids.value_or(o.quick ? 2 : order.size());
  bool made = false;
  for (std::size_t i = 0; i < std::min(limit, order.size()); ++i) {
    const std::string& name = order[i];
    const fs::path stamp = p.grids / (name + ".key");
    const fs::path video = p.grids / (name + ".mp4"), sheet = p.grids / (name + ".png");
    if (fs::exists(video) && fs::exists(sheet) && fs::exists(stamp) &&
        read_file(stamp) == keys[name])
      continue;
    GridOptions grid;
    grid.utterance = name;
    grid.out = video;
    grid.sheet = sheet;
    console().print(format_grid_summary(make_comparison_grid(p, grid)));
    write_file(stamp, keys[name]);
    made = true;
  }
  return made;
}

void write_timings(const RunOptions& o, const WorkLayout& p,
                   const std::vector<StageTiming>& stages) {
  write_run_timings(p.timings(), {LASYN_VERSION, p.corpus.string(),
                                  read_corpus_manifest(p.corpus).utterances.size(), o.quick,
                                  render_description(o), stages});
}

StudyInitOptions study_options(const RunOptions& o, const fs::path& stimuli,
                               const fs::path& study) {
  StudyInitOptions options{stimuli, study};
  if (!o.study_design.empty())
    options.design = parse_study_design(read_file(o.study_design), o.study_design.string());
  return options;
}

// A study is made once: it may hold participants' answers by the next run.
bool make_run_study(const RunOptions& o, const WorkLayout& p) {
  if (std::filesystem::exists(study_database_path(p.study))) {
    console().print(fmt::format("{} holds a study already; it is kept (remove it for a new one)\n",
                                p.study.string()));
    return false;
  }
  console().print(format_study_init_summary(init_study(study_options(o, p.stimuli, p.study))));
  return true;
}

// Simulated raters take a study of their own, made afresh, so that the real one never holds
// their answers; the analysis of it shows the analysis at work in the report.
void simulate_run_study(const RunOptions& o, const WorkLayout& p) {
  fs::remove_all(p.simulated_study());
  console().print(
      format_study_init_summary(init_study(study_options(o, p.stimuli, p.simulated_study()))));
  StudySimulationOptions simulation;
  simulation.study = p.simulated_study();
  simulation.participants = o.simulated_participants;
  console().print(format_study_simulation_summary(simulation, simulate_study(simulation)));
  PerceptionAnalysisInput input;
  input.study = p.simulated_study();
  console().print(format_perception_analysis_summary(
      analyse_perception_test(input, p.simulated_analysis()), p.simulated_analysis()));
}

}  // namespace

std::vector<StageTiming> run_pipeline(const RunOptions& o) {
  const WorkLayout p = WorkLayout::of_run(o.out, o.corpus);
  RunStages stages(p.stage_keys());
  std::string key;
  if (o.corpus) {
    key = given_corpus_key(*o.corpus);
  } else {
    key = fmt::format("demo corpus {} utterances, seed 1, 16000 Hz, lasyn {}",
                      o.utterances.value_or(o.quick ? kQuickRunUtterances : kDefaultRunUtterances),
                      LASYN_VERSION);
  }
  stages.run("corpus", key, {p.corpus / kCorpusManifestName, p.corpus_stats()},
             [&] { make_corpus(o, p); });
  key = next_stage_key(key, "prepare: defaults");
  stages.run("prepare", key, {p.visual().model(), p.audio().model()}, [&] { prepare(p); });
  key = next_stage_key(key, "train: defaults");
  stages.run("train", key, {p.visual().voice().htsvoice(), p.audio().voice().htsvoice()},
             [&] { train(p); });
  key = next_stage_key(key, "synth: defaults, DSM");
  stages.run("synth", key, {p.synth_visual / "scores.csv", p.synth_audio / "scores.csv"},
             [&] { synthesize(p); });

  console().print("== stimuli\n");
  Stopwatch clock;
  const StimuliResult stimuli = make_run_stimuli(o, p);
  stages.record("stimuli", clock.seconds(), stimuli.videos_made == 0);
  console().print("== grids\n");
  clock.restart();
  const bool grids = make_grids(o, p);
  stages.record("grids", clock.seconds(), !grids);

  if (o.study) {
    console().print("== study\n");
    clock.restart();
    const bool made = make_run_study(o, p);
    stages.record("study", clock.seconds(), !made);
  }
  if (o.simulated_participants > 0) {
    // As current as the stimuli it rates and the raters' number.
    key = fmt::format("simulated study: {} participants, design {}, stimuli {}",
                      o.simulated_participants, o.study_design.string(),
                      sha256_file(p.stimuli_manifest()));
    stages.run("simulated-study", key, {p.simulated_analysis() / "report.html"},
               [&] { simulate_run_study(o, p); });
  }

  console().print("== report\n");
  write_timings(o, p, stages.timings());
  write_run_report(p);
  console().print(fmt::format("wrote {}\n", p.report().string()));
  return stages.timings();
}

}  // namespace lasyn
