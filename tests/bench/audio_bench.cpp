// Speed of the audio chain against hts_engine, as real-time factors (RTF = seconds of processing
// / seconds of audio; below 1 is faster than real time) on one thread and on two:
//   analysis    analyse_audio of every recording of the corpus, CheapTrick and Mcep spectra;
//               the two threads run utterances in parallel (parallel_for) with analyse_audio's
//               own threads at 1, as prepare_audio does it;
//   generation  generate_from_voice for every utterance's full-context labels
//               (WORK/audio/voice/full/NAME.lab, durations forced as hts_engine -vp forces them);
//   vocoding    vocode of the generated parameters with Excitation::Pulse and Excitation::Dsm;
//   synthesis   generation then pulse vocoding of each utterance in one pass: what hts_engine
//               does per label file, so the figure its time is compared with;
//   hts_engine  /usr/bin/hts_engine -m voice.htsvoice -vp -ow NAME.wav NAME.lab over the same
//               label files, one process at a time and two at a time. Each process loads the
//               voice again; hts_engine_startup times a run on a one-label file to show that
//               share.
// Parallel runs split utterances between threads (or processes), so the RTF of two threads is
// that of the whole set's wall-clock time. N threads also run on N cores only (CoreLimit), since
// generate_from_voice's MLPG spreads its dimensions over every core whatever the caller does. Each
// RTF is also given of CPU time (all of lasyn's threads; hts_engine's processes, from getrusage),
// which still compares the two programs when other jobs share the cores and wall-clock times do
// not. The audio seconds of generation, vocoding and hts_engine are those synthesized (frames x
// frame period), of analysis those recorded.
//
// Setup, once into /tmp/lasyn_audio_bench: a 40-utterance demo corpus (or LASYN_BENCH_CORPUS),
// prepare_audio and the audio voice trained on all of it (train_modality, hold_out 0). A later
// run on the same corpus reuses them. At the end it prints the table of RTFs and the ratio
// hts_engine / lasyn synthesis at equal parallelism (above 1: lasyn is faster), and writes them
// for tests/bench/RESULTS.md (bench_markdown.hpp).

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <sched.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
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

#include "bench_markdown.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "core/rng.hpp"
#include "corpus/demo/demo_corpus.hpp"
#include "formats/audio_file.hpp"
#include "formats/audio_model.hpp"
#include "formats/corpus_manifest.hpp"
#include "formats/eigenresidual_file.hpp"
#include "formats/htk_label.hpp"
#include "formats/htsvoice.hpp"
#include "prepare/audio_prepare.hpp"
#include "synth/audio_features.hpp"
#include "synth/vocoder.hpp"
#include "synth/voice_generation.hpp"
#include "train/voice_training.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

constexpr std::size_t kCorpusUtterances = 40;
constexpr unsigned kSetupThreads = 2;
constexpr const char* kHtsEngine = "/usr/bin/hts_engine";
constexpr std::uint64_t kNoiseSeed = 1;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

const fs::path& scratch() {
  static const fs::path dir = fs::temp_directory_path() / "lasyn_audio_bench";
  return dir;
}

// A subset of the demo corpus keeps the setup (analysis and training) to a minute or two. One
// of another size, left by an earlier version of this benchmark, is made again.
const fs::path& corpus() {
  static const fs::path dir = [] {
    if (const char* given = std::getenv("LASYN_BENCH_CORPUS")) return fs::path(given);
    const fs::path generated = scratch() / "corpus";
    if (fs::exists(generated / "corpus.json") &&
        lasyn::read_corpus_manifest(generated).utterances.size() == kCorpusUtterances)
      return generated;
    std::printf("writing a %zu-utterance demo corpus into %s...\n", kCorpusUtterances,
                generated.c_str());
    fs::remove_all(generated);
    lasyn::DemoCorpusOptions options;
    options.utterances = static_cast<int>(kCorpusUtterances);
    options.threads = kSetupThreads;
    lasyn::write_demo_corpus(generated, options);
    return generated;
  }();
  return dir;
}

// The prepared and trained work directory. A stamp holds the path and manifest of the corpus it
// came from, so that a run on another corpus does not time a stale voice.
const fs::path& work() {
  static const fs::path dir = [] {
    const fs::path w = scratch() / "work";
    const fs::path stamp = w / "bench_corpus.txt";
    const std::string source =
        fs::absolute(corpus()).string() + "\n" + lasyn::read_file(corpus() / "corpus.json");
    const fs::path voice = w / "audio" / "voice";
    const bool fresh = fs::exists(voice / "voice.htsvoice") &&
                       fs::exists(voice / "eigenresidual.txt") && fs::exists(stamp) &&
                       lasyn::read_file(stamp) == source;
    if (!fresh) {
      auto start = std::chrono::steady_clock::now();
      std::printf("preparing the audio of %s into %s...\n", corpus().c_str(), w.c_str());
      lasyn::AudioPrepareOptions prepare;
      prepare.threads = kSetupThreads;
      lasyn::prepare_audio(lasyn::WorkLayout::of_work(corpus(), w), prepare);
      std::printf("prepared in %.1f s; training the audio voice...\n", seconds_since(start));
      start = std::chrono::steady_clock::now();
      lasyn::VoiceTrainingOptions train;
      train.modality = "audio";
      train.hold_out = 0;
      train.training.estep.threads = kSetupThreads;
      lasyn::train_modality(lasyn::WorkLayout::of_work({}, w), train);
      std::printf("trained in %.1f s\n", seconds_since(start));
      lasyn::write_file(stamp, source);
    }
    return w;
  }();
  return dir;
}

const fs::path& voice_path() {
  static const fs::path path = work() / "audio" / "voice" / "voice.htsvoice";
  return path;
}

const lasyn::AudioModel& audio_model() {
  static const lasyn::AudioModel model = lasyn::read_audio_model(work() / "audio" / "model.json");
  return model;
}

const lasyn::HtsVoice& voice() {
  static const lasyn::HtsVoice v = lasyn::read_htsvoice(voice_path());
  return v;
}

const lasyn::Eigenresidual& eigenresidual() {
  static const lasyn::Eigenresidual e =
      lasyn::read_eigenresidual(work() / "audio" / "voice" / "eigenresidual.txt");
  return e;
}

// Every recording of the corpus, read once, so that analysis is timed without file reading.
struct Recordings {
  std::vector<lasyn::Audio> audio;
  double seconds = 0;
};

const Recordings& recordings() {
  static const Recordings r = [] {
    const lasyn::CorpusManifest manifest = lasyn::read_corpus_manifest(corpus());
    Recordings out;
    out.audio.resize(manifest.utterances.size());
    lasyn::parallel_for(
        out.audio.size(),
        [&](std::size_t i) {
          out.audio[i] = lasyn::read_audio(corpus() / manifest.utterances[i].wav);
        },
        kSetupThreads);
    for (const lasyn::Audio& a : out.audio) out.seconds += a.duration();
    return out;
  }();
  return r;
}

// The label files train_modality wrote, in name order: what hts_engine reads, and read back
// for generate_from_voice so that both synthesize exactly the same labels.
struct LabelSet {
  std::vector<fs::path> files;
  std::vector<std::vector<lasyn::Label>> labels;
};

const LabelSet& label_set() {
  static const LabelSet set = [] {
    LabelSet s;
    for (const auto& entry : fs::directory_iterator(work() / "audio" / "voice" / "full"))
      if (entry.path().extension() == ".lab") s.files.push_back(entry.path());
    std::sort(s.files.begin(), s.files.end());
    for (const fs::path& file : s.files) s.labels.push_back(lasyn::read_labels(file));
    return s;
  }();
  return set;
}

// What the vocoder takes: mel-cepstra and F0 in Hz (0 where unvoiced).
struct Track {
  Eigen::MatrixXd mel_cepstrum;
  std::vector<double> f0;
};

Track generate(const std::vector<lasyn::Label>& labels) {
  const lasyn::GeneratedParameters p = lasyn::generate_from_voice(voice(), labels);
  Track track{p.streams.at(0), {}};
  const Eigen::MatrixXd& lf0 = p.streams.at(1);
  for (Eigen::Index t = 0; t < lf0.rows(); ++t)
    track.f0.push_back(p.voiced.at(1)[std::size_t(t)] ? std::exp(lf0(t, 0)) : 0.0);
  return track;
}

// Each utterance's generated parameters, made once for the vocoding benchmarks.
struct Generated {
  std::vector<Track> tracks;
  double seconds = 0;  // of audio they synthesize
};

const Generated& generated() {
  static const Generated g = [] {
    const LabelSet& set = label_set();
    Generated out;
    out.tracks.resize(set.labels.size());
    lasyn::parallel_for(
        set.labels.size(), [&](std::size_t u) { out.tracks[u] = generate(set.labels[u]); },
        kSetupThreads);
    for (const Track& t : out.tracks)
      out.seconds += double(t.f0.size()) * voice().frame_period / voice().sampling_frequency;
    return out;
  }();
  return g;
}

// Seeded per utterance, as synthesize_audio seeds it, so the noise does not depend on threads.
std::vector<double> vocode(const Track& track, lasyn::Excitation excitation, std::size_t u) {
  const lasyn::AudioModel& m = audio_model();
  lasyn::VocoderOptions options;
  options.sample_rate = m.sample_rate;
  options.frame_period = m.frame_period;
  options.alpha = m.alpha;
  options.excitation = excitation;
  options.seed = lasyn::Rng(kNoiseSeed).fork(u).next_u64();
  return lasyn::vocode(track.mel_cepstrum, track.f0, options, eigenresidual().waveform);
}

// Keeps the calling thread, and the threads and processes it starts, on its first `cores` CPUs
// while it lives: lasyn parallelises inside a step too (MLPG over dimensions on every core), so
// that "1 thread" means one core, as one hts_engine process has.
class CoreLimit {
 public:
  explicit CoreLimit(int cores) {
    if (sched_getaffinity(0, sizeof saved_, &saved_) != 0)
      throw lasyn::Error("cannot read the CPU affinity of the benchmark");
    cpu_set_t limited;
    CPU_ZERO(&limited);
    for (int cpu = 0, kept = 0; cpu < CPU_SETSIZE && kept < cores; ++cpu)
      if (CPU_ISSET(cpu, &saved_)) {
        CPU_SET(cpu, &limited);
        ++kept;
      }
    if (sched_setaffinity(0, sizeof limited, &limited) != 0)
      throw lasyn::Error("cannot limit the benchmark to " + std::to_string(cores) + " cores");
  }
  ~CoreLimit() { sched_setaffinity(0, sizeof saved_, &saved_); }
  CoreLimit(const CoreLimit&) = delete;
  CoreLimit& operator=(const CoreLimit&) = delete;

 private:
  cpu_set_t saved_;
};

// Seconds of wall-clock and of CPU. The CPU figure (all of lasyn's threads, or all of
// hts_engine's processes) holds up when other jobs share the cores and wall-clock does not.
struct Timing {
  double real = 0, cpu = 0;
};

double cpu_seconds(const timespec& t) { return double(t.tv_sec) + 1e-9 * double(t.tv_nsec); }
double cpu_seconds(const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); }

enum class CpuOf { Self, Children };

double cpu_now(CpuOf of) {
  if (of == CpuOf::Self) {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return cpu_seconds(t);
  }
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);  // the processes waited for so far
  return cpu_seconds(usage.ru_utime) + cpu_seconds(usage.ru_stime);
}

// Accumulates the timed sections of a benchmark's loop.
class Timer {
 public:
  explicit Timer(CpuOf of = CpuOf::Self) : of_(of) {}
  void start() {
    real_start_ = std::chrono::steady_clock::now();
    cpu_start_ = cpu_now(of_);
  }
  void stop() {
    total_.real += seconds_since(real_start_);
    total_.cpu += cpu_now(of_) - cpu_start_;
  }
  const Timing& total() const { return total_; }

 private:
  CpuOf of_;
  std::chrono::steady_clock::time_point real_start_;
  double cpu_start_ = 0;
  Timing total_;
};

// Per stage and thread count, the RTF of wall-clock and of CPU time, for the table at the end;
// the last run of a benchmark wins.
std::map<std::string, std::map<int, Timing>>& rtf_table() {
  static std::map<std::string, std::map<int, Timing>> table;
  return table;
}

void report(benchmark::State& state, const std::string& stage, int threads, const Timer& timer,
            double audio_seconds, std::size_t utterances) {
  const double per_audio_second = static_cast<double>(state.iterations()) * audio_seconds;
  const Timing rtf{timer.total().real / per_audio_second, timer.total().cpu / per_audio_second};
  rtf_table()[stage][threads] = rtf;
  state.counters["rtf"] = rtf.real;
  state.counters["cpu_rtf"] = rtf.cpu;
  state.counters["audio_s"] = audio_seconds;
  state.counters["utterances"] = static_cast<double>(utterances);
}

void BM_Analysis(benchmark::State& state, lasyn::SpectrumMethod method) {
  const int threads = static_cast<int>(state.range(0));
  const CoreLimit cores(threads);
  const Recordings& r = recordings();
  lasyn::AudioFeatureOptions options;
  options.spectrum = method;
  options.alpha = audio_model().alpha;
  options.threads = 1;
  std::vector<std::size_t> frames(r.audio.size());
  Timer timer;
  for (auto _ : state) {
    timer.start();
    lasyn::parallel_for(
        r.audio.size(),
        [&](std::size_t i) {
          const lasyn::AudioFeatures f =
              lasyn::analyse_audio(r.audio[i].samples, r.audio[i].sample_rate, options);
          frames[i] = f.f0.size();
        },
        static_cast<unsigned>(threads));
    timer.stop();
  }
  report(state, std::string("analysis ") + lasyn::spectrum_method_name(method), threads, timer,
         r.seconds, r.audio.size());
  double total = 0;
  for (std::size_t f : frames) total += static_cast<double>(f);
  state.counters["frames"] = total;
}

void BM_Generation(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const CoreLimit cores(threads);
  const LabelSet& set = label_set();
  std::vector<std::size_t> frames(set.labels.size());
  Timer timer;
  for (auto _ : state) {
    timer.start();
    lasyn::parallel_for(
        set.labels.size(),
        [&](std::size_t u) {
          frames[u] = static_cast<std::size_t>(
              lasyn::generate_from_voice(voice(), set.labels[u]).streams.front().rows());
        },
        static_cast<unsigned>(threads));
    timer.stop();
  }
  report(state, "generation", threads, timer, generated().seconds, set.labels.size());
  double total = 0;
  for (std::size_t f : frames) total += static_cast<double>(f);
  state.counters["frames"] = total;
}

void BM_Vocoding(benchmark::State& state, lasyn::Excitation excitation) {
  const int threads = static_cast<int>(state.range(0));
  const CoreLimit cores(threads);
  const Generated& g = generated();
  eigenresidual();
  std::vector<std::size_t> samples(g.tracks.size());
  Timer timer;
  for (auto _ : state) {
    timer.start();
    lasyn::parallel_for(
        g.tracks.size(),
        [&](std::size_t u) { samples[u] = vocode(g.tracks[u], excitation, u).size(); },
        static_cast<unsigned>(threads));
    timer.stop();
  }
  report(state, std::string("vocoding ") + lasyn::excitation_name(excitation), threads, timer,
         g.seconds, g.tracks.size());
  double total = 0;
  for (std::size_t s : samples) total += static_cast<double>(s);
  state.counters["samples"] = total;
}

const char* const kLasynSynthesis = "lasyn generation + pulse";

void BM_Synthesis(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const CoreLimit cores(threads);
  const LabelSet& set = label_set();
  std::vector<std::size_t> samples(set.labels.size());
  Timer timer;
  for (auto _ : state) {
    timer.start();
    lasyn::parallel_for(
        set.labels.size(),
        [&](std::size_t u) {
          samples[u] = vocode(generate(set.labels[u]), lasyn::Excitation::Pulse, u).size();
        },
        static_cast<unsigned>(threads));
    timer.stop();
  }
  report(state, kLasynSynthesis, threads, timer, generated().seconds, set.labels.size());
  double total = 0;
  for (std::size_t s : samples) total += static_cast<double>(s);
  state.counters["samples"] = total;
}

// Runs hts_engine on one label file, its output thrown away; posix_spawn rather than system()
// because two threads launch processes at once.
void run_hts_engine(const fs::path& label, const fs::path& wav) {
  std::vector<std::string> args = {kHtsEngine, "-m",         voice_path().string(), "-vp",
                                   "-ow",      wav.string(), label.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, kHtsEngine, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) throw lasyn::Error(std::string(kHtsEngine) + ": cannot be started");
  int status = 0;
  if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw lasyn::Error(std::string(kHtsEngine) + " failed on " + label.string());
}

// The samples of a 16-bit mono WAV with the canonical 44-byte header hts_engine writes.
double wav_samples(const fs::path& wav) { return double(fs::file_size(wav) - 44) / 2; }

// Times `files` synthesized by hts_engine, `processes` at a time; the CPU time is hts_engine's.
void time_hts_engine(benchmark::State& state, const std::string& stage,
                     const std::vector<fs::path>& files, double audio_seconds) {
  const int processes = static_cast<int>(state.range(0));
  const CoreLimit cores(processes);
  if (!fs::exists(kHtsEngine)) {
    state.SkipWithError("/usr/bin/hts_engine is not installed");
    return;
  }
  const fs::path out = scratch() / "hts_engine";
  fs::create_directories(out);
  const auto wav = [&](std::size_t u) { return out / (files[u].stem().string() + ".wav"); };
  Timer timer(CpuOf::Children);
  for (auto _ : state) {
    timer.start();
    try {
      lasyn::parallel_for(
          files.size(), [&](std::size_t u) { run_hts_engine(files[u], wav(u)); },
          static_cast<unsigned>(processes));
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
    timer.stop();
  }
  report(state, stage, processes, timer, audio_seconds, files.size());
  double samples = 0;
  for (std::size_t u = 0; u < files.size(); ++u) samples += wav_samples(wav(u));
  state.counters["samples"] = samples;
}

const char* const kHtsEngineStage = "hts_engine";

void BM_HtsEngine(benchmark::State& state) {
  time_hts_engine(state, kHtsEngineStage, label_set().files, generated().seconds);
}

// The shortest label with two frames per state, moved to time 0: a run that is almost all
// process start and voice loading.
const fs::path& one_label_file() {
  static const fs::path file = [] {
    const double frame = double(voice().frame_period) / voice().sampling_frequency;
    const std::int64_t needed = lasyn::to_htk_units(2 * voice().num_states * frame);
    const lasyn::Label* shortest = nullptr;
    for (const std::vector<lasyn::Label>& labels : label_set().labels)
      for (const lasyn::Label& l : labels)
        if (l.end - l.start >= needed &&
            (!shortest || l.end - l.start < shortest->end - shortest->start))
          shortest = &l;
    if (!shortest) throw lasyn::Error("no label has two frames per state");
    const fs::path path = scratch() / "one_label.lab";
    lasyn::write_labels(path, {{0, shortest->end - shortest->start, shortest->name, std::nullopt}});
    return path;
  }();
  return file;
}

const char* const kStartupStage = "hts_engine_startup";

double one_label_seconds() {
  return lasyn::to_seconds(lasyn::read_labels(one_label_file()).front().end);
}

void BM_HtsEngineStartup(benchmark::State& state) {
  time_hts_engine(state, kStartupStage, {one_label_file()}, one_label_seconds());
}

// Every benchmark on 1 and 2 threads (processes for hts_engine). CPU time is the whole
// process's, so CPU / real time says how many cores lasyn kept busy; hts_engine's own CPU time
// is its counter hts_cpu_s.
void register_benchmarks() {
  std::vector<benchmark::internal::Benchmark*> all;
  for (lasyn::SpectrumMethod method :
       {lasyn::SpectrumMethod::CheapTrick, lasyn::SpectrumMethod::Mcep})
    all.push_back(benchmark::RegisterBenchmark(
        (std::string("BM_Analysis_") + lasyn::spectrum_method_name(method)).c_str(), BM_Analysis,
        method));
  all.push_back(benchmark::RegisterBenchmark("BM_Generation", BM_Generation));
  for (lasyn::Excitation excitation : {lasyn::Excitation::Pulse, lasyn::Excitation::Dsm})
    all.push_back(benchmark::RegisterBenchmark(
        (std::string("BM_Vocoding_") + lasyn::excitation_name(excitation)).c_str(), BM_Vocoding,
        excitation));
  all.push_back(benchmark::RegisterBenchmark("BM_Synthesis", BM_Synthesis));
  for (benchmark::internal::Benchmark* b : all) b->ArgName("threads")->Arg(1)->Arg(2);
  all.push_back(benchmark::RegisterBenchmark("BM_HtsEngine", BM_HtsEngine));
  all.back()->ArgName("processes")->Arg(1)->Arg(2);
  all.push_back(benchmark::RegisterBenchmark("BM_HtsEngineStartup", BM_HtsEngineStartup));
  all.back()->ArgName("processes")->Arg(1);
  for (benchmark::internal::Benchmark* b : all)
    b->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
}

std::optional<Timing> rtf_of(const std::string& stage, int threads) {
  const auto& table = rtf_table();
  const auto row = table.find(stage);
  if (row == table.end() || !row->second.count(threads)) return std::nullopt;
  return row->second.at(threads);
}

std::string rtf_cell(const std::string& stage, int threads) {
  const std::optional<Timing> rtf = rtf_of(stage, threads);
  if (!rtf) return "-";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.4f (%.4f)", rtf->real, rtf->cpu);
  return buffer;
}

// hts_engine's RTF over lasyn's, of wall-clock and of CPU time: above 1, lasyn is faster.
void print_ratio(const char* what, int threads, const std::optional<Timing>& lasyn_rtf) {
  const std::optional<Timing> hts = rtf_of(kHtsEngineStage, threads);
  if (!hts || !lasyn_rtf) return;
  std::printf("  %-36s %d: %6.2f x wall-clock, %6.2f x CPU\n", what, threads,
              hts->real / lasyn_rtf->real, hts->cpu / lasyn_rtf->cpu);
}

void print_summary() {
  std::printf(
      "\nreal-time factor, processing s / audio s: wall-clock (CPU of all threads/processes)\n");
  std::printf("  %-26s %-20s %-20s\n", "stage", "1 thread", "2 threads");
  const std::vector<std::string> stages = {"analysis cheaptrick", "analysis mcep", "generation",
                                           "vocoding pulse",      "vocoding dsm",  kLasynSynthesis,
                                           kHtsEngineStage};
  for (const std::string& stage : stages)
    std::printf("  %-26s %-20s %-20s\n", stage.c_str(), rtf_cell(stage, 1).c_str(),
                rtf_cell(stage, 2).c_str());
  std::printf(
      "\nhts_engine / lasyn generation + pulse vocoding (same labels, same voice),\n"
      "on 1 and 2 threads (hts_engine: processes):\n");
  for (int threads : {1, 2})
    print_ratio("lasyn in one pass", threads, rtf_of(kLasynSynthesis, threads));
  for (int threads : {1, 2}) {
    const std::optional<Timing> generation = rtf_of("generation", threads);
    const std::optional<Timing> pulse = rtf_of("vocoding pulse", threads);
    if (generation && pulse)
      print_ratio("lasyn stages summed", threads,
                  Timing{generation->real + pulse->real, generation->cpu + pulse->cpu});
  }
  const std::optional<Timing> startup = rtf_of(kStartupStage, 1);
  const std::optional<Timing> hts = rtf_of(kHtsEngineStage, 1);
  if (startup && hts) {
    const double per_process = startup->real * one_label_seconds();
    const double share =
        per_process * double(label_set().files.size()) / (hts->real * generated().seconds);
    std::printf(
        "  hts_engine start + voice load + one label: %.1f ms a process, %.0f%% of its "
        "1-process time\n",
        1e3 * per_process, 100 * share);
  }
}

std::string markdown_cell(const std::string& stage, int threads) {
  const std::optional<Timing> rtf = rtf_of(stage, threads);
  return rtf ? fmt::format("{:.4f} ({:.4f})", rtf->real, rtf->cpu) : "-";
}

void write_results() {
  lasyn::bench::MarkdownTable table({"stage", "1 thread", "2 threads"});
  const std::vector<std::pair<std::string, std::string>> stages = {
      {"analysis cheaptrick", "analysis, CheapTrick envelope (F0, envelope, mel-cepstrum)"},
      {"analysis mcep", "analysis, `mcep` on the windowed frame"},
      {"generation", "generation (forced durations, MLPG, GV)"},
      {"vocoding pulse", "vocoding, pulse excitation"},
      {"vocoding dsm", "vocoding, DSM excitation"},
      {kLasynSynthesis, "generation + pulse vocoding in one pass"},
      {kHtsEngineStage, "`hts_engine -vp -ow` on the same labels and voice (processes)"}};
  for (const auto& [stage, title] : stages)
    table.row({title, markdown_cell(stage, 1), markdown_cell(stage, 2)});
  std::string text =
      "## audio_bench: the audio chain against hts_engine\n\n" +
      fmt::format(
          "{} recordings ({:.1f} s of audio) of {} and the audio voice "
          "trained on it; {} label files ({:.1f} s synthesized). Real-time factor = processing "
          "seconds / audio seconds (lower is faster), wall-clock and, in brackets, CPU time of "
          "all threads or processes.\n\n",
          recordings().audio.size(), recordings().seconds,
          std::getenv("LASYN_BENCH_CORPUS")
              ? fmt::format("`{}`", std::getenv("LASYN_BENCH_CORPUS"))
              : fmt::format("a {}-utterance demo corpus", kCorpusUtterances),
          label_set().files.size(), generated().seconds) +
      table.str();
  std::string ratios;
  for (int threads : {1, 2}) {
    const std::optional<Timing> hts = rtf_of(kHtsEngineStage, threads);
    const std::optional<Timing> lasyn_rtf = rtf_of(kLasynSynthesis, threads);
    if (hts && lasyn_rtf)
      ratios += fmt::format(
          "- {} {}: hts_engine takes {:.2f} times lasyn's wall-clock time, "
          "{:.2f} times its CPU time\n",
          threads, threads == 1 ? "thread (process)" : "threads (processes)",
          hts->real / lasyn_rtf->real, hts->cpu / lasyn_rtf->cpu);
  }
  const std::optional<Timing> startup = rtf_of(kStartupStage, 1);
  const std::optional<Timing> hts = rtf_of(kHtsEngineStage, 1);
  if (startup && hts) {
    const double per_process = startup->real * one_label_seconds();
    const double share =
        per_process * double(label_set().files.size()) / (hts->real * generated().seconds);
    ratios += fmt::format(
        "- an hts_engine process that loads the voice and synthesizes one label takes {:.1f} ms, "
        "{:.0f} % of its one-process time above\n",
        1e3 * per_process, 100 * share);
  }
  if (!ratios.empty())
    text +=
        "\nSynthesis from labels, hts_engine against lasyn (same labels, same voice):\n\n" + ratios;
  lasyn::bench::write_markdown_section(text);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  const auto start = std::chrono::steady_clock::now();
  std::printf("setting up (corpus, audio preparation, voice training, generation)...\n");
  generated();
  recordings();
  std::printf(
      "set up in %.1f s: %zu recordings, %.1f s of audio; %zu label files, %.1f s "
      "synthesized at %d Hz\n",
      seconds_since(start), recordings().audio.size(), recordings().seconds,
      label_set().files.size(), generated().seconds, voice().sampling_frequency);
  register_benchmarks();
  benchmark::RunSpecifiedBenchmarks();
  print_summary();
  write_results();
  benchmark::Shutdown();
  return 0;
}
