#include "run/run_pipeline.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "core/files.hpp"
#include "core/sha256.hpp"
#include "core/stopwatch.hpp"
#include "corpus/demo/demo_corpus.hpp"
#include "formats/corpus_manifest.hpp"
#include "prepare/audio_prepare.hpp"
#include "synthesis/audio_synthesis.hpp"
#include "stimuli/comparison_grid.hpp"
#include "corpus/stats/corpus_stats.hpp"
#include "report/run_report.hpp"
#include "stimuli/stimulus_batch.hpp"
#include "prepare/visual_prepare.hpp"
#include "synthesis/visual_synthesis.hpp"
#include "train/voice_training.hpp"

namespace lasyn {
namespace fs = std::filesystem;

namespace {

struct RunLayout {
  fs::path out, corpus, work, synth_motion, synth_audio, stimuli, grids;

  RunLayout(const RunOptions& o)
      : out(o.out),
        corpus(o.corpus.value_or(o.out / "corpus")),
        work(o.out / "work"),
        synth_motion(work / "synth" / "visual"),
        synth_audio(work / "synth" / "audio"),
        stimuli(o.out / "stimuli"),
        grids(stimuli / "grids") {}
};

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

void make_corpus(const RunOptions& o, const RunLayout& p) {
  if (!o.corpus) {
    DemoCorpusOptions demo;
    demo.utterances = o.utterances.value_or(o.quick ? kQuickRunUtterances : kDefaultRunUtterances);
    const CorpusManifest manifest = write_demo_corpus(p.corpus, demo);
    std::printf("wrote %zu utterances to %s\n", manifest.utterances.size(), p.corpus.c_str());
  }
  const CorpusStats stats = compute_corpus_stats(p.corpus, CorpusStatsOptions{});
  std::fputs(format_corpus_stats_summary(stats).c_str(), stdout);
  write_file(p.out / "corpus-stats.json", corpus_stats_json(stats).dump(2) + "\n");
}

void prepare(const RunLayout& p) {
  const VisualPrepareResult visual = prepare_visual(p.corpus, p.work, VisualPrepareOptions{});
  for (const std::string& warning : visual.warnings)
    std::fprintf(stderr, "lasyn: warning: %s\n", warning.c_str());
  std::fputs(format_visual_prepare_summary(visual).c_str(), stdout);
  std::fputs(
      format_audio_prepare_summary(prepare_audio(p.corpus, p.work, AudioPrepareOptions{})).c_str(),
      stdout);
}

void train(const RunLayout& p) {
  for (const char* modality : {"visual", "audio"}) {
    VoiceTrainingOptions options;
    options.modality = modality;
    options.training.progress = [](const std::string& line) {
      std::fprintf(stderr, "%s\n", line.c_str());
    };
    std::fputs(format_voice_training_summary(train_modality(p.work, options)).c_str(), stdout);
  }
}

void synthesize(const RunLayout& p) {
  VisualSynthesisOptions visual;
  visual.corpus = p.corpus;
  const VisualSynthesisResult motion = synthesize_visual(p.work, p.synth_motion, visual);
  write_file(p.synth_motion / "scores.csv", visual_synthesis_scores_csv(motion));
  std::fputs(format_visual_synthesis_summary(motion).c_str(), stdout);
  AudioSynthesisOptions audio;
  audio.corpus = p.corpus;
  const AudioSynthesisResult laughter = synthesize_audio(p.work, p.synth_audio, audio);
  write_file(p.synth_audio / "scores.csv", audio_synthesis_scores_csv(laughter));
  std::fputs(format_audio_synthesis_summary(laughter).c_str(), stdout);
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

StimuliResult make_run_stimuli(const RunOptions& o, const RunLayout& p) {
  StimuliOptions s;
  s.sources = {p.corpus, p.work, p.synth_motion, p.synth_audio};
  s.out = p.stimuli;
  s.scene = o.scene;
  s.overrides = render_overrides(o);
  const StimuliResult result = make_stimuli(s);
  std::fputs(format_stimuli_summary(result).c_str(), stdout);
  return result;
}

// One grid per laugh of the manifest (the first `limit`), remade when its stimuli changed.
bool make_grids(const RunOptions& o, const RunLayout& p) {
  const nlohmann::json manifest = nlohmann::json::parse(read_file(p.stimuli / "manifest.json"));
  std::map<std::string, std::string> keys;  // utterance -> its four videos' hashes
  std::vector<std::string> order;
  for (const nlohmann::json& video : manifest["stimuli"]) {
    const std::string name = video["utterance"];
    if (!keys.count(name)) order.push_back(name);
    keys[name] += video["sha256"].get<std::string>() + "\n";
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
    grid.stimuli = p.stimuli;
    grid.utterance = name;
    grid.out = video;
    grid.sheet = sheet;
    std::fputs(format_grid_summary(make_comparison_grid(grid)).c_str(), stdout);
    write_file(stamp, keys[name]);
    made = true;
  }
  return made;
}

void write_timings(const RunOptions& o, const RunLayout& p,
                   const std::vector<StageTiming>& stages) {
  nlohmann::json list = nlohmann::json::array();
  for (const StageTiming& s : stages)
    list.push_back({{"name", s.name}, {"seconds", s.seconds}, {"skipped", s.skipped}});
  const nlohmann::json timings{{"lasyn_version", LASYN_VERSION},
                               {"corpus", p.corpus.string()},
                               {"utterances", read_corpus_manifest(p.corpus).utterances.size()},
                               {"quick", o.quick},
                               {"render", render_description(o)},
                               {"stages", list}};
  write_file(p.out / "timings.json", timings.dump(2) + "\n");
}

}  // namespace

std::vector<StageTiming> run_pipeline(const RunOptions& o) {
  const RunLayout p(o);
  RunStages stages(p.out);
  std::string key;
  if (o.corpus) {
    key = given_corpus_key(*o.corpus);
  } else {
    key = fmt::format("demo corpus {} utterances, seed 1, 16000 Hz, lasyn {}",
                      o.utterances.value_or(o.quick ? kQuickRunUtterances : kDefaultRunUtterances),
                      LASYN_VERSION);
  }
  stages.run("corpus", key, {p.corpus / kCorpusManifestName, p.out / "corpus-stats.json"},
             [&] { make_corpus(o, p); });
  key = next_stage_key(key, "prepare: defaults");
  stages.run("prepare", key, {p.work / "visual" / "model.json", p.work / "audio" / "model.json"},
             [&] { prepare(p); });
  key = next_stage_key(key, "train: defaults");
  stages.run("train", key,
             {p.work / "visual" / "voice" / "voice.htsvoice",
              p.work / "audio" / "voice" / "voice.htsvoice"},
             [&] { train(p); });
  key = next_stage_key(key, "synth: defaults, DSM");
  stages.run("synth", key, {p.synth_motion / "scores.csv", p.synth_audio / "scores.csv"},
             [&] { synthesize(p); });

  std::printf("== stimuli\n");
  Stopwatch clock;
  const StimuliResult stimuli = make_run_stimuli(o, p);
  stages.record("stimuli", clock.seconds(), stimuli.videos_made == 0);
  std::printf("== grids\n");
  clock.restart();
  const bool grids = make_grids(o, p);
  stages.record("grids", clock.seconds(), !grids);

  std::printf("== report\n");
  write_timings(o, p, stages.timings());
  write_run_report(p.out);
  std::printf("wrote %s\n", (p.out / "report.html").c_str());
  return stages.timings();
}

}  // namespace lasyn
