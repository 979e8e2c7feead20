// The audio half of `lasyn prepare`, `lasyn train` and `lasyn synth` on a small generated
// corpus: the same bytes whatever the thread count, a voice that Debian's hts_engine generates
// the same parameters from, WAV files exactly as long as their transcriptions, DSM less buzzy
// than pulse excitation, and bad input reported by name without touching earlier results.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/files.hpp"
#include "formats/audio_file.hpp"
#include "formats/eigenresidual_file.hpp"
#include "formats/htk_label.hpp"
#include "formats/htk_parameters.hpp"
#include "formats/htsvoice.hpp"
#include "tests/support/command.hpp"
#include "tests/support/file_tree.hpp"
#include "tests/support/float32_file.hpp"
#include "tests/support/hts_engine_oracle.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_programs;
using testing_support::oracle_missing;

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing_support::expect_one_line_error;
using testing_support::lasyn_command;
using testing_support::read_float32;
using testing_support::run_command;
using testing_support::ScratchDir;
using testing_support::tree_contents;

class AudioCli : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("audio_cli");
    const auto c = run_command(
        lasyn_command("corpus --out " + corpus().string() + " --utterances 16 --seed 5"));
    ASSERT_EQ(c.exit_code, 0) << c.err;
    const auto p = prepare(work(), "--threads 2");
    ASSERT_EQ(p.exit_code, 0) << p.err;
    *prepare_summary() = p.out;
    const auto t = train(work(), "--hold-out 0.2 --iterations 2 --threads 2");
    ASSERT_EQ(t.exit_code, 0) << t.err;
    *train_summary() = t.out;
  }
  static void TearDownTestSuite() { delete dir_; }

  static fs::path corpus() { return dir_->path() / "corpus"; }
  static fs::path work() { return dir_->path() / "work"; }
  static fs::path voice_dir() { return work() / "audio" / "voice"; }
  static std::string* prepare_summary() {
    static std::string text;
    return &text;
  }
  static std::string* train_summary() {
    static std::string text;
    return &text;
  }

  static testing_support::CommandResult prepare(const fs::path& work, const std::string& extra) {
    return run_command(lasyn_command("prepare --modality audio --corpus " + corpus().string() +
                                     " --work " + work.string() + " " + extra));
  }
  static testing_support::CommandResult train(const fs::path& work, const std::string& extra) {
    return run_command(
        lasyn_command("train --modality audio --work " + work.string() + " " + extra));
  }
  static testing_support::CommandResult synth(const fs::path& out, const std::string& extra) {
    return run_command(lasyn_command("synth --modality audio --work " + work().string() +
                                     " --out " + out.string() + " " + extra));
  }

  static std::vector<std::string> held_out() {
    return nlohmann::json::parse(read_file(voice_dir() / "summary.json"))["held_out"]
        .get<std::vector<std::string>>();
  }

  static ScratchDir* dir_;
};

ScratchDir* AudioCli::dir_ = nullptr;

TEST_F(AudioCli, PrepareWritesTheSameBytesWhateverTheThreadCount) {
  const auto r = prepare(dir_->path() / "work1", "--threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto one = tree_contents(dir_->path() / "work1" / "audio");
  EXPECT_EQ(one.size(), 16u * 2 + 3);  // cmp and lab per utterance, model, utterances, summary
  const auto two = tree_contents(work() / "audio");
  for (const auto& [name, bytes] : one) {
    if (name.rfind("voice", 0) == 0) continue;  // the trained voice is only in work()
    EXPECT_TRUE(two.count(name) && two.at(name) == bytes) << name;
  }
  EXPECT_THAT(*prepare_summary(),
              HasSubstr("cheaptrick envelope, mel-cepstrum of order 34 (alpha 0.42)"));
  // 35 coefficients and log F0, each with two deltas, every 5 ms.
  const std::string cmp = read_file(work() / "audio" / "cmp" / "laugh_001.cmp");
  EXPECT_EQ(cmp.substr(4, 4), std::string("\x50\xc3\x00\x00", 4));  // 50000 x 100 ns
  EXPECT_EQ(static_cast<unsigned char>(cmp[8]) | static_cast<unsigned char>(cmp[9]) << 8, 108 * 4);
}

TEST_F(AudioCli, TheMcepMethodGivesOtherSpectraAndTheSameF0) {
  const fs::path other = dir_->path() / "work_mcep";
  const auto r = prepare(other, "--spectrum mcep");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("mcep envelope"));
  const auto a = read_htk_parameters(work() / "audio" / "cmp" / "laugh_002.cmp");
  const auto b = read_htk_parameters(other / "audio" / "cmp" / "laugh_002.cmp");
  ASSERT_EQ(a.data.size(), b.data.size());
  double spectrum_difference = 0;
  for (std::size_t t = 0; t < a.frames(); ++t) {
    spectrum_difference += std::abs(a.data[t * 108 + 5] - b.data[t * 108 + 5]);
    EXPECT_EQ(a.data[t * 108 + 105], b.data[t * 108 + 105]) << t;  // log F0
  }
  EXPECT_GT(spectrum_difference / double(a.frames()), 1e-3);
}

TEST_F(AudioCli, TrainWritesAVoiceWithItsEigenresidual) {
  EXPECT_THAT(*train_summary(), HasSubstr("DSM eigenresidual"));
  const HtsVoice voice = read_htsvoice(voice_dir() / "voice.htsvoice");
  EXPECT_EQ(voice.sampling_frequency, 16000);
  EXPECT_EQ(voice.frame_period, 80);
  ASSERT_EQ(voice.streams.size(), 2u);
  EXPECT_EQ(voice.streams[0].option, "ALPHA=0.42");
  EXPECT_EQ(voice.gv_off_context, std::vector<std::string>{"*-sil+*"});
  const Eigenresidual e = read_eigenresidual(voice_dir() / "eigenresidual.txt");
  EXPECT_EQ(e.sample_rate, 16000);
  EXPECT_EQ(e.waveform.size(), 2 * e.period());
  EXPECT_LT(e.waveform[e.period()], 0);  // the glottal closure's negative spike

  const fs::path again = dir_->path() / "work_again";
  fs::copy(work(), again, fs::copy_options::recursive);
  fs::remove_all(again / "audio" / "voice");
  const auto r = train(again, "--hold-out 0.2 --iterations 2 --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(tree_contents(again / "audio" / "voice") == tree_contents(voice_dir()));
}

TEST_F(AudioCli, HtsEngineGeneratesTheSameParametersFromTheVoice) {
  if (oracle_missing(missing_programs({testing_support::kHtsEngine}))) return;
  const std::string name = held_out().front();
  const fs::path out = dir_->path() / "synth_parameters";
  const auto r = synth(out, "--utterance " + name + " --parameters --vocoder pulse");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const ScratchDir hts("audio_cli_hts");
  const auto h =
      testing_support::run_hts_engine_into(hts.path(), (voice_dir() / "voice.htsvoice").string(),
                                           voice_dir() / "full" / (name + ".lab"), "-vp");
  ASSERT_EQ(h.run.exit_code, 0) << h.run.err;
  const std::vector<float> om = read_float32(h.spectrum), of = read_float32(h.lf0);
  const std::vector<float> mcp = read_float32(out / (name + ".mcp"));
  const std::vector<float> lf0 = read_float32(out / (name + ".lf0"));
  ASSERT_EQ(mcp.size(), om.size());
  ASSERT_EQ(lf0.size(), of.size());
  EXPECT_EQ(mcp.size(), 35 * lf0.size());
  double worst = 0;
  int voiced = 0;
  for (std::size_t i = 0; i < mcp.size(); ++i)
    worst = std::max(worst, double(std::abs(mcp[i] - om[i])));
  for (std::size_t t = 0; t < lf0.size(); ++t) {
    ASSERT_EQ(lf0[t] > -1e9f, of[t] > -1e9f) << t;
    if (of[t] > -1e9f) {
      ++voiced;
      worst = std::max(worst, double(std::abs(lf0[t] - of[t])));
    }
  }
  EXPECT_GT(voiced, 20);
  EXPECT_LT(worst, 1e-4);
  std::cout << "  " << name << ": " << lf0.size() << " frames, " << voiced
            << " voiced; largest difference " << worst << "\n";
}

TEST_F(AudioCli, WavesAreAsLongAsTheirTranscriptionsAndDsmIsLessBuzzy) {
  const fs::path out = dir_->path() / "synth";
  const auto r = synth(out, "--all --vocoder both --corpus " + corpus().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("16 utterances"));
  for (int u = 1; u <= 16; ++u) {
    char name[32];
    std::snprintf(name, sizeof name, "laugh_%03d", u);
    const std::vector<Label> labels = read_labels(corpus() / "lab" / (std::string(name) + ".lab"));
    const auto samples = std::size_t(std::llround(to_seconds(labels.back().end) * 16000));
    for (const char* excitation : {"pulse", "dsm"}) {
      const Audio audio = read_audio(out / excitation / (std::string(name) + ".wav"));
      EXPECT_EQ(audio.sample_rate, 16000);
      EXPECT_EQ(audio.samples.size(), samples) << name << " " << excitation;
    }
  }
  // scores.csv: per utterance the HNR above 4 kHz of the original, pulse and DSM (last three).
  std::istringstream csv(read_file(out / "scores.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_THAT(line, testing::EndsWith("original_hnr_db,pulse_hnr_db,dsm_hnr_db"));
  double pulse = 0, dsm = 0, original = 0;
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<double> cells;
    std::istringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(std::atof(cell.c_str()));
    if (line.find(",train,") == std::string::npos && line.find(",held-out,") == std::string::npos)
      continue;
    if (std::isnan(cells.back())) continue;  // no voiced frame
    original += cells[cells.size() - 3];
    pulse += cells[cells.size() - 2];
    dsm += cells.back();
    ++rows;
  }
  ASSERT_GT(rows, 5);
  EXPECT_GT(pulse / rows, dsm / rows + 3);                          // clearly less buzzy
  EXPECT_LT(std::abs(dsm - original), std::abs(pulse - original));  // closer to the original
}

TEST_F(AudioCli, BadInputNamesTheFileAndKeepsEarlierResults) {
  // A transcription with a gap: the previous WORK/audio stays as it was.
  const fs::path bad_corpus = dir_->path() / "bad_corpus";
  fs::copy(corpus(), bad_corpus, fs::copy_options::recursive);
  const fs::path lab = bad_corpus / "lab" / "laugh_003.lab";
  std::vector<Label> labels = read_labels(lab);
  ASSERT_GT(labels.size(), 2u);
  labels[1].start += 10000;
  write_labels(lab, labels);
  const fs::path bad_work = dir_->path() / "bad_work";
  fs::create_directories(bad_work);
  fs::copy(work() / "audio", bad_work / "audio", fs::copy_options::recursive);
  const auto before = tree_contents(bad_work / "audio");
  expect_one_line_error(
      run_command(lasyn_command("prepare --modality audio --corpus " + bad_corpus.string() +
                                " --work " + bad_work.string())),
      lab.string() + ":2: label starts at");
  EXPECT_TRUE(tree_contents(bad_work / "audio") == before);

  // A voice without its eigenresidual cannot vocode with DSM, but can with pulses.
  const fs::path w = dir_->path() / "work_no_eigen";
  fs::copy(work(), w, fs::copy_options::recursive);
  fs::remove(w / "audio" / "voice" / "eigenresidual.txt");
  const std::string name = held_out().front();
  expect_one_line_error(
      run_command(lasyn_command("synth --modality audio --work " + w.string() + " --out " +
                                (dir_->path() / "x").string() + " --utterance " + name)),
      (w / "audio" / "voice" / "eigenresidual.txt").string());
  EXPECT_EQ(
      run_command(lasyn_command("synth --modality audio --vocoder pulse --work " + w.string() +
                                " --out " + (dir_->path() / "x").string() + " --utterance " + name))
          .exit_code,
      0);
  EXPECT_EQ(
      run_command(lasyn_command("prepare --modality audio --corpus a --work b --spectrum straight"))
          .exit_code,
      2);
}

}  // namespace
}  // namespace lasyn
