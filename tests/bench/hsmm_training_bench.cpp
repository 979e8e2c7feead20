// HSMM training and parameter generation on the demo corpus's visual data (what `lasyn prepare`
// writes, prepared here into a scratch directory): one EM iteration of the monophone models on
// 25%, 50% and 100% of the trainable utterances, on one thread and on two; the whole train_voice
// on two threads; and generate_from_voice over every utterance's labels with the trained voice.
// Set LASYN_BENCH_CORPUS to an existing corpus to skip generating one. At the end it prints the
// one-thread / two-thread ratio of each corpus size and how the time grows with the frames, and
// writes the figures for tests/bench/RESULTS.md (bench_markdown.hpp).
//
// Every benchmark uses all the trainable utterances (no hold-out), so that "100%" is the whole
// visual corpus the paper's criterion lets train.

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "bench_corpus.hpp"
#include "bench_markdown.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "formats/laughter_context.hpp"
#include "formats/question_file.hpp"
#include "prepare/visual_prepare.hpp"
#include "synth/hsmm_training.hpp"
#include "synth/voice_export.hpp"
#include "synth/voice_generation.hpp"
#include "train/voice_data.hpp"

namespace {

namespace fs = std::filesystem;

constexpr int kStates = 5;
constexpr unsigned kSetupThreads = 2;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

const fs::path& scratch() {
  static const fs::path dir = fs::temp_directory_path() / "lasyn_hsmm_training_bench";
  return dir;
}

const fs::path& corpus() {
  static const fs::path dir = lasyn::bench_corpus(scratch());
  return dir;
}

// The prepared work directory. A stamp names the corpus it was prepared from, so that a run on
// another LASYN_BENCH_CORPUS does not train on stale data.
const fs::path& work() {
  static const fs::path dir = [] {
    const fs::path w = scratch() / "work";
    const fs::path stamp = w / "bench_corpus.txt";
    const std::string source = fs::absolute(corpus()).string() + "\n";
    const bool fresh = fs::exists(w / "visual" / "model.json") && fs::exists(stamp) &&
                       lasyn::read_file(stamp) == source;
    if (!fresh) {
      std::printf("preparing %s into %s...\n", corpus().c_str(), w.c_str());
      lasyn::VisualPrepareOptions options;
      options.threads = kSetupThreads;
      lasyn::prepare_visual(lasyn::WorkLayout::of_work(corpus(), w), options);
      lasyn::write_file(stamp, source);
    }
    return w;
  }();
  return dir;
}

const lasyn::VoiceData& voice_data() {
  static const lasyn::VoiceData data =
      lasyn::read_voice_data(lasyn::WorkLayout::of_work({}, work()), "visual");
  return data;
}

// The trainable utterances, in name order, loaded as train/voice_training.cpp loads them.
const lasyn::TrainingData& all_trainable() {
  static const lasyn::TrainingData training = [] {
    const lasyn::VoiceData& data = voice_data();
    std::vector<std::size_t> index;
    for (std::size_t u = 0; u < data.names.size(); ++u)
      if (data.trainable[u]) index.push_back(u);
    lasyn::TrainingData t;
    t.layout = data.layout;
    t.utterances.resize(index.size());
    lasyn::parallel_for(
        index.size(),
        [&](std::size_t i) { t.utterances[i] = lasyn::load_training_utterance(data, index[i]); },
        kSetupThreads);
    for (std::size_t u : index) {
      const std::vector<lasyn::Label> full = lasyn::full_context_labels(
          data.mono[u], data.context, data.files.label(data.names[u]).string());
      t.units.emplace_back();
      t.contexts.emplace_back();
      for (std::size_t l = 0; l < full.size(); ++l) {
        t.units.back().push_back(data.mono[u][l].name);
        t.contexts.back().push_back(full[l].name);
      }
    }
    return t;
  }();
  return training;
}

std::size_t trainable_count() { return all_trainable().utterances.size(); }

std::size_t subset_size(int percent) {
  return std::max<std::size_t>(1, (trainable_count() * percent + 50) / 100);
}

// The first `count` trainable utterances by name.
const lasyn::TrainingData& training_subset(std::size_t count) {
  static std::map<std::size_t, lasyn::TrainingData> subsets;
  auto found = subsets.find(count);
  if (found != subsets.end()) return found->second;
  const lasyn::TrainingData& all = all_trainable();
  lasyn::TrainingData t;
  t.layout = all.layout;
  t.utterances.assign(all.utterances.begin(), all.utterances.begin() + count);
  t.units.assign(all.units.begin(), all.units.begin() + count);
  t.contexts.assign(all.contexts.begin(), all.contexts.begin() + count);
  return subsets.emplace(count, std::move(t)).first->second;
}

const lasyn::VarianceFloors& floors() {
  static const lasyn::VarianceFloors f =
      lasyn::variance_floors(all_trainable(), lasyn::TrainingOptions{}.variance_floor, kStates);
  return f;
}

struct Monophones {
  std::vector<std::string> units;
  lasyn::ModelSet set;
};

// One segmental-k-means-initialised model per unit from all the trainable utterances, as
// train_voice starts its monophone stage; every subset is timed with the same models, so that
// only the amount of data differs between sizes.
const Monophones& monophones() {
  static const Monophones m = [] {
    const lasyn::TrainingData& data = all_trainable();
    std::map<std::string, std::vector<lasyn::SegmentRef>> segments;
    for (std::size_t u = 0; u < data.utterances.size(); ++u) {
      const lasyn::TrainingUtterance& utt = data.utterances[u];
      for (std::size_t l = 0; l < utt.label_starts.size(); ++l) {
        const int end = l + 1 < utt.label_starts.size() ? utt.label_starts[l + 1]
                                                        : static_cast<int>(utt.frames.rows());
        segments[data.units[u][l]].push_back(
            {&utt.frames, utt.label_starts[l], end - utt.label_starts[l]});
      }
    }
    Monophones out{{}, lasyn::ModelSet::empty(data.layout, kStates)};
    for (const auto& [unit, refs] : segments) {
      const lasyn::UnitInitialisation init =
          lasyn::initialise_unit(data.layout, kStates, refs, floors());
      for (std::size_t s = 0; s < out.set.pdfs.size(); ++s)
        for (int k = 0; k < kStates; ++k) out.set.pdfs[s][k].push_back(init.pdfs[s][k]);
      out.set.durations.push_back(init.duration);
      out.units.push_back(unit);
    }
    return out;
  }();
  return m;
}

std::vector<std::vector<lasyn::ModelRef>> monophone_refs(const lasyn::TrainingData& data) {
  const Monophones& m = monophones();
  const std::size_t streams = data.layout.streams.size();
  std::vector<std::vector<lasyn::ModelRef>> refs(data.utterances.size());
  for (std::size_t u = 0; u < refs.size(); ++u)
    for (const std::string& unit : data.units[u]) {
      const int index = static_cast<int>(std::lower_bound(m.units.begin(), m.units.end(), unit) -
                                         m.units.begin());
      refs[u].push_back(
          {std::vector<std::vector<int>>(streams, std::vector<int>(kStates, index)), index});
    }
  return refs;
}

double frames_of(const lasyn::TrainingData& data) {
  double frames = 0;
  for (const lasyn::TrainingUtterance& utt : data.utterances)
    frames += static_cast<double>(utt.frames.rows());
  return frames;
}

// One EM iteration: the E-step (accumulate_statistics) then the M-step (reestimate), always
// from the initial models so that every iteration does the same work.
void BM_EmIteration(benchmark::State& state) {
  const lasyn::TrainingData& data = training_subset(static_cast<std::size_t>(state.range(1)));
  const auto refs = monophone_refs(data);
  lasyn::EStepOptions options;
  options.threads = static_cast<unsigned>(state.range(0));
  double estep = 0, mstep = 0, aligned = 0, log_likelihood = 0;
  for (auto _ : state) {
    lasyn::ModelSet set = monophones().set;
    auto start = std::chrono::steady_clock::now();
    const lasyn::ModelSetStatistics stats =
        lasyn::accumulate_statistics(set, data.utterances, refs, options);
    estep += seconds_since(start);
    start = std::chrono::steady_clock::now();
    lasyn::reestimate(set, stats, floors());
    mstep += seconds_since(start);
    aligned = stats.frames;
    log_likelihood = stats.log_likelihood_per_frame();
    benchmark::DoNotOptimize(set.durations.data());
  }
  const double frames = frames_of(data);
  state.counters["utterances"] = static_cast<double>(data.utterances.size());
  state.counters["frames"] = frames;
  state.counters["aligned_frames"] = aligned;
  state.counters["ll_per_frame"] = log_likelihood;
  state.counters["estep_s"] = benchmark::Counter(estep, benchmark::Counter::kAvgIterations);
  state.counters["mstep_s"] = benchmark::Counter(mstep, benchmark::Counter::kAvgIterations);
  state.counters["frames_per_s"] =
      benchmark::Counter(frames, benchmark::Counter::kIsIterationInvariantRate);
}

// Filled by BM_TrainVoice; BM_GenerateVisual trains it if run alone.
std::optional<lasyn::TrainedVoice>& trained_slot() {
  static std::optional<lasyn::TrainedVoice> voice;
  return voice;
}

lasyn::TrainingOptions train_options() {
  lasyn::TrainingOptions options;
  options.estep.threads = 2;
  return options;
}

const std::vector<lasyn::HtsQuestion>& questions() {
  static const std::vector<lasyn::HtsQuestion> q =
      lasyn::laughter_questions(all_trainable().contexts);
  return q;
}

double mean(const std::vector<double>& values) {
  double sum = 0;
  for (double v : values) sum += v;
  return values.empty() ? NAN : sum / static_cast<double>(values.size());
}

// What BM_TrainVoice and BM_GenerateVisual measured, for the markdown section.
struct WholeVoice {
  double train_seconds = NAN, frames = 0, contexts = 0, duration_leaves = 0;
  double generated_frames = 0, generation_seconds = NAN;
  std::size_t generated_utterances = 0;
};

WholeVoice& whole_voice() {
  static WholeVoice w;
  return w;
}

void BM_TrainVoice(benchmark::State& state) {
  const lasyn::TrainingData& data = all_trainable();
  questions();
  double seconds = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    trained_slot() = lasyn::train_voice(data, questions(), train_options());
    seconds += seconds_since(start);
  }
  const lasyn::TrainedVoice& voice = *trained_slot();
  state.counters["frames"] = frames_of(data);
  state.counters["contexts"] = voice.contexts;
  state.counters["questions"] = static_cast<double>(questions().size());
  state.counters["duration_leaves"] = static_cast<double>(voice.models.durations.size());
  state.counters["total_s"] = benchmark::Counter(seconds, benchmark::Counter::kAvgIterations);
  // What is not an embedded-training E-step: initialisation, the full-context E-step, the
  // trees, global variance.
  double other = seconds / static_cast<double>(state.iterations());
  for (const lasyn::StageLog& stage : voice.stages) {
    state.counters[stage.name + "_estep_s"] = mean(stage.seconds);
    state.counters[stage.name + "_estep_count"] = static_cast<double>(stage.seconds.size());
    for (double s : stage.seconds) other -= s;
  }
  state.counters["other_s"] = other;
  WholeVoice& w = whole_voice();
  w.train_seconds = seconds / static_cast<double>(state.iterations());
  w.frames = frames_of(data);
  w.contexts = voice.contexts;
  w.duration_leaves = static_cast<double>(voice.models.durations.size());
}

const lasyn::TrainedVoice& trained_voice() {
  if (!trained_slot()) {
    std::printf("training the voice for generation...\n");
    trained_slot() = lasyn::train_voice(all_trainable(), questions(), train_options());
  }
  return *trained_slot();
}

// Every transcribed utterance's full-context labels (trainable or not): the labels the voice
// is asked to render with their transcribed durations.
const std::vector<std::vector<lasyn::Label>>& generation_labels() {
  static const std::vector<std::vector<lasyn::Label>> labels = [] {
    const lasyn::VoiceData& data = voice_data();
    std::vector<std::vector<lasyn::Label>> out;
    for (std::size_t u = 0; u < data.names.size(); ++u)
      out.push_back(lasyn::full_context_labels(data.mono[u], data.context,
                                               data.files.label(data.names[u]).string()));
    return out;
  }();
  return labels;
}

void BM_GenerateVisual(benchmark::State& state) {
  lasyn::VoiceExportOptions settings;
  settings.frame_period =
      static_cast<int>(std::lround(settings.sampling_frequency / voice_data().frame_rate));
  const lasyn::HtsVoice voice = lasyn::export_voice(trained_voice(), settings);
  const auto& labels = generation_labels();
  double frames = 0, seconds = 0;
  for (auto _ : state) {
    frames = 0;
    const auto start = std::chrono::steady_clock::now();
    for (const std::vector<lasyn::Label>& utterance : labels) {
      const lasyn::GeneratedParameters p = lasyn::generate_from_voice(voice, utterance);
      frames += static_cast<double>(p.streams.front().rows());
    }
    seconds += seconds_since(start);
  }
  WholeVoice& w = whole_voice();
  w.generated_frames = frames;
  w.generated_utterances = labels.size();
  w.generation_seconds = seconds / static_cast<double>(state.iterations());
  state.counters["utterances"] = static_cast<double>(labels.size());
  state.counters["frames"] = frames;
  state.counters["frames_per_s"] =
      benchmark::Counter(frames, benchmark::Counter::kIsIterationInvariantRate);
}

constexpr int kPercents[] = {25, 50, 100};
constexpr int kEmIterations = 3;

// Registered once the data are loaded: the corpus sizes are counts of utterances. CPU time is
// the whole process's, so CPU / real time says how many cores the trainer kept busy (the figure
// that still means something when other jobs share the machine and the real-time ratio does not).
void register_benchmarks() {
  auto* em = benchmark::RegisterBenchmark("BM_EmIteration", BM_EmIteration);
  em->ArgNames({"threads", "utterances"});
  for (int threads : {1, 2})
    for (int percent : kPercents) em->Args({threads, static_cast<long>(subset_size(percent))});
  em->Iterations(kEmIterations)->Unit(benchmark::kSecond)->MeasureProcessCPUTime()->UseRealTime();
  benchmark::RegisterBenchmark("BM_TrainVoice", BM_TrainVoice)
      ->Iterations(1)
      ->Unit(benchmark::kSecond)
      ->MeasureProcessCPUTime()
      ->UseRealTime();
  benchmark::RegisterBenchmark("BM_GenerateVisual", BM_GenerateVisual)
      ->Iterations(2)
      ->Unit(benchmark::kSecond)
      ->UseRealTime();
}

// Remembers the real and CPU seconds per iteration of each benchmark run.
class TimingReporter : public benchmark::ConsoleReporter {
 public:
  // Colour only on a terminal, so that a captured run reads as plain text.
  TimingReporter() : ConsoleReporter(isatty(fileno(stdout)) ? OO_ColorTabular : OO_Tabular) {}
  struct Seconds {
    double real = NAN, cpu = NAN;
  };
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs)
      if (run.run_type == Run::RT_Iteration && run.iterations > 0) {
        const double n = static_cast<double>(run.iterations);
        seconds_[run.run_name.str()] = {run.real_accumulated_time / n,
                                        run.cpu_accumulated_time / n};
      }
  }
  Seconds seconds(const std::string& name) const {
    const auto found = seconds_.find(name);
    return found == seconds_.end() ? Seconds{} : found->second;
  }

 private:
  std::map<std::string, Seconds> seconds_;
};

void write_results(const TimingReporter& reporter) {
  const auto em = [&](int threads, int percent) {
    return reporter.seconds("BM_EmIteration/threads:" + std::to_string(threads) +
                            "/utterances:" + std::to_string(subset_size(percent)) + "/iterations:" +
                            std::to_string(kEmIterations) + "/process_time/real_time");
  };
  lasyn::bench::MarkdownTable table({"share of the corpus", "utterances", "frames",
                                     "1 thread s (cores)", "2 threads s (cores)", "1 / 2 ratio",
                                     "µs per frame, 2 threads"});
  for (int percent : kPercents) {
    const TimingReporter::Seconds one = em(1, percent), two = em(2, percent);
    if (std::isnan(one.real) && std::isnan(two.real)) continue;
    const std::size_t count = subset_size(percent);
    const double frames = frames_of(training_subset(count));
    table.row({fmt::format("{} %", percent), fmt::format("{}", count),
               fmt::format("{:.0f}", frames),
               fmt::format("{:.3f} ({:.2f})", one.real, one.cpu / one.real),
               fmt::format("{:.3f} ({:.2f})", two.real, two.cpu / two.real),
               fmt::format("{:.2f}", one.real / two.real),
               fmt::format("{:.2f}", 1e6 * two.real / frames)});
  }
  const WholeVoice& w = whole_voice();
  std::string text =
      "## hsmm_training_bench: HSMM training and generation of the visual voice\n\n" +
      fmt::format(
          "On the visual data `lasyn prepare` makes of {}: all {} trainable utterances, "
          "no hold-out.\n\n",
          lasyn::bench_corpus_name(), trainable_count()) +
      "One EM iteration of the monophones (E-step and M-step, from the same initial models "
      "at every size), wall-clock seconds; cores = CPU time / wall-clock time.\n\n" +
      table.str();
  if (!std::isnan(w.train_seconds))
    text += fmt::format(
        "\nThe whole `train_voice` on two threads: {:.1f} s for {:.0f} frames ({:.0f} full "
        "contexts, {:.0f} duration leaves).\n",
        w.train_seconds, w.frames, w.contexts, w.duration_leaves);
  if (!std::isnan(w.generation_seconds))
    text += fmt::format(
        "\nGeneration (`generate_from_voice`, utterance after utterance; its MLPG spreads the "
        "dimensions over the cores) of all {} utterances' labels: {:.0f} frames in {:.3f} s, "
        "{:.0f} frames per second.\n",
        w.generated_utterances, w.generated_frames, w.generation_seconds,
        w.generated_frames / w.generation_seconds);
  lasyn::bench::write_markdown_section(text);
}

void print_em_summary(const TimingReporter& reporter) {
  const auto em = [&](int threads, int percent) {
    return reporter.seconds("BM_EmIteration/threads:" + std::to_string(threads) +
                            "/utterances:" + std::to_string(subset_size(percent)) + "/iterations:" +
                            std::to_string(kEmIterations) + "/process_time/real_time");
  };
  bool header = false;
  for (int percent : kPercents) {
    const TimingReporter::Seconds one = em(1, percent), two = em(2, percent);
    if (std::isnan(one.real) && std::isnan(two.real)) continue;
    if (!header) {
      std::printf("\none monophone EM iteration (E-step + M-step), real s; cores = CPU / real\n");
      std::printf(
          "   %%  utts   frames    1 thread (cores)   2 threads (cores)  1/2 ratio  "
          "us/frame (2 thr)\n");
      header = true;
    }
    const std::size_t count = subset_size(percent);
    const double frames = frames_of(training_subset(count));
    std::printf("  %3d  %4zu %8.0f  %8.3f s (%4.2f)   %8.3f s (%4.2f)   %8.2f   %8.2f\n", percent,
                count, frames, one.real, one.cpu / one.real, two.real, two.cpu / two.real,
                one.real / two.real, 1e6 * two.real / frames);
  }
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const auto start = std::chrono::steady_clock::now();
  std::printf("setting up (corpus, visual preparation, monophone initialisation)...\n");
  monophones();
  std::printf("set up in %.1f s: %zu trainable utterances of %zu, %.0f frames\n",
              seconds_since(start), trainable_count(), voice_data().names.size(),
              frames_of(all_trainable()));
  register_benchmarks();
  TimingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  print_em_summary(reporter);
  write_results(reporter);
  benchmark::Shutdown();
  return 0;
}
