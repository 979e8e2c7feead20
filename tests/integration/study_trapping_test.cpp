// The trapping video `lasyn study init` makes when the design asks for one: an H.264/AAC MP4
// at the stimuli's size and rate whose sound is espeak-ng's CLI reading the same instruction
// (the envelopes of the two agree), whose picture carries the instruction's text, and which
// the study shows every participant once, never first.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/files.hpp"
#include "formats/audio_file.hpp"
#include "formats/stimulus_manifest.hpp"
#include "study/sqlite_database.hpp"
#include "study/study_schema.hpp"
#include "tests/support/command.hpp"
#include "tests/support/ffmpeg_reader.hpp"
#include "tests/support/ffprobe.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/run_quick_fixture.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

using namespace testing_support;

// RMS over 10 ms frames.
std::vector<double> envelope(const std::vector<float>& samples, int rate) {
  const std::size_t frame = static_cast<std::size_t>(rate / 100);
  std::vector<double> rms;
  for (std::size_t i = 0; i + frame <= samples.size(); i += frame) {
    double sum = 0;
    for (std::size_t k = i; k < i + frame; ++k) sum += samples[k] * samples[k];
    rms.push_back(std::sqrt(sum / static_cast<double>(frame)));
  }
  return rms;
}

// Frames from the first to the last above a tenth of the loudest: how long the speech lasts.
double voiced_frames(const std::vector<double>& rms) {
  const double loud = 0.1 * *std::max_element(rms.begin(), rms.end());
  const auto first = std::find_if(rms.begin(), rms.end(), [&](double v) { return v > loud; });
  const auto last = std::find_if(rms.rbegin(), rms.rend(), [&](double v) { return v > loud; });
  return static_cast<double>(std::distance(first, last.base()));
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  const auto mean = [n](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n), 0.0) /
           static_cast<double>(n);
  };
  const double ma = mean(a), mb = mean(b);
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ab += (a[i] - ma) * (b[i] - mb);
    aa += (a[i] - ma) * (a[i] - ma);
    bb += (b[i] - mb) * (b[i] - mb);
  }
  return ab / std::sqrt(aa * bb);
}

TEST(StudyTrapping, TheTrappingVideoSaysAndShowsTheScoreToGive) {
  if (oracle_missing(missing_programs({"espeak-ng", "ffmpeg", "ffprobe"}))) return;
  const ScratchDir dir("study_trapping");
  const std::filesystem::path stimuli = run_quick_fixture() / "out/stimuli";
  write_file(dir / "design.json",
             R"({"videos_per_participant": 3, "quality_control": {"trapping": {"score": 3}}})");
  run_checked(lasyn_command("study init --stimuli " + stimuli.string() + " --out " +
                            (dir / "study").string() + " --design " +
                            (dir / "design.json").string()));
  const std::filesystem::path video = dir / "study/trapping.mp4";
  const StimulusManifest manifest = read_stimulus_manifest(stimuli / "manifest.json");
  const MediaProbe probe = probe_media(video);
  EXPECT_EQ(probe.video["codec_name"], "h264");
  EXPECT_EQ(probe.audio["codec_name"], "aac");
  EXPECT_EQ(probe.video["width"], manifest.videos[0].width);
  EXPECT_EQ(probe.video["height"], manifest.videos[0].height);
  EXPECT_EQ(probe.video["r_frame_rate"], fmt::format("{}/1", manifest.videos[0].fps));

  // espeak-ng's own program reads the same instruction: the two envelopes agree, the
  // video's starting after its quarter second of silence.
  run_checked("espeak-ng -v en -w " + (dir / "cli.wav").string() +
              " 'This is an attention check. Please give this video the score 3, good, on every "
              "question.'");
  const Audio cli = read_audio(dir / "cli.wav");
  const std::vector<float> ours = ffmpeg_audio(video, static_cast<int>(cli.sample_rate));
  const std::vector<double> a = envelope(cli.samples, static_cast<int>(cli.sample_rate));
  std::vector<double> b = envelope(ours, static_cast<int>(cli.sample_rate));
  ASSERT_GT(b.size(), a.size() + 25);
  b.erase(b.begin(), b.begin() + 25);
  EXPECT_GT(correlation(a, b), 0.95);
  EXPECT_NEAR(voiced_frames(b), voiced_frames(a), 5) << "in 10 ms frames";

  // The picture: dark, with the text's light ink.
  const std::string pictures = ffmpeg_pictures(video, "rgb24");
  const std::size_t frame_bytes =
      static_cast<std::size_t>(3 * manifest.videos[0].width * manifest.videos[0].height);
  std::size_t ink = 0;
  for (std::size_t i = 0; i + 2 < frame_bytes; i += 3)
    ink += static_cast<unsigned char>(pictures[i]) > 128;
  EXPECT_GT(ink, frame_bytes / 3 / 50) << "no text drawn";
  EXPECT_LT(ink, frame_bytes / 3 / 2);

  SqliteDatabase db = open_study_database(dir / "study");
  EXPECT_EQ(db.single_integer("SELECT COUNT(*) FROM videos WHERE role = 'trapping' AND condition = "
                              "'' AND utterance = ''"),
            1);
}

}  // namespace
}  // namespace lasyn
