// `lasyn corpus import` on a raw corpus this test makes from the demo corpus: the head-frame
// markers of three utterances carried into a z-up capture volume in millimetres, renamed, with a
// two-marker head rig, a dropped, a kept and an unmapped marker, and gaps; two written as 120 Hz
// C3D files, one as a 100 Hz TRC file. The imported corpus must give the original markers back.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>

#include "core/files.hpp"
#include "face/face_bvh.hpp"
#include "face/marker_set.hpp"
#include "face/world_markers.hpp"
#include "formats/c3d.hpp"
#include "formats/corpus_manifest.hpp"
#include "formats/trc.hpp"
#include "tests/support/command.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing_support::expect_one_line_error;
using testing_support::lasyn_command;
using testing_support::run_command;
using testing_support::ScratchDir;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// lasyn world (y up, z forward) -> the capture volume (z up, the subject facing -y).
Eigen::Matrix3d volume_axes() {
  Eigen::Matrix3d a;
  a << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return a;
}

// Head-rig markers, head frame, cm: above the forehead and at the left temple.
const Eigen::Vector3d kRigTop(0, 14, 2), kRigSide(7, 9, -1);

struct Gap {
  int marker;  // file marker index
  Eigen::Index first, frames;
};

// File markers: the 33 renamed, HeadRig:Top, HeadRig:Side, Body:Chest, Face:Extra1, Mystery.
std::vector<std::string> file_names() {
  std::vector<std::string> names;
  for (const MarkerInfo& m : marker_set()) names.push_back("Face:" + std::string(m.name));
  for (const char* n : {"HeadRig:Top", "HeadRig:Side", "Body:Chest", "Face:Extra1", "Mystery"})
    names.emplace_back(n);
  return names;
}

std::string marker_map_json() {
  nlohmann::json markers;
  for (const MarkerInfo& m : marker_set()) markers["Face:" + std::string(m.name)] = m.name;
  markers["HeadRig:Top"] = "rigid";
  markers["HeadRig:Side"] = "rigid";
  markers["Body:Chest"] = "drop";
  markers["Face:Extra1"] = "keep";
  return nlohmann::json{{"format", "lasyn-marker-map"}, {"markers", markers}}.dump(2);
}

// The world position (cm, lasyn axes) of every file marker at time t, linearly interpolated
// between the motion's 100 Hz frames.
Eigen::VectorXd world_at(const FaceMotion& motion, double t) {
  const double u = std::min(t * motion.frame_rate, static_cast<double>(motion.frames() - 1));
  const auto i = static_cast<std::size_t>(std::floor(u));
  const std::size_t j = std::min(i + 1, motion.frames() - 1);
  const double s = u - static_cast<double>(i);
  Eigen::VectorXd out(3 * 38);
  const auto frame_point = [&](std::size_t f, const Eigen::Vector3d& head) {
    return motion.head[f].to_world(head);
  };
  for (int m = 0; m < 38; ++m) {
    const auto point = [&](std::size_t f) -> Eigen::Vector3d {
      const auto row = static_cast<Eigen::Index>(f);
      if (m < kMarkerCount)
        return frame_point(f, motion.markers.row(row).segment<3>(3 * m).transpose());
      if (m == 33) return frame_point(f, kRigTop);
      if (m == 34) return frame_point(f, kRigSide);
      if (m == 35) return frame_point(f, Eigen::Vector3d(0, -25, 5));  // on the chest
      return frame_point(f, motion.markers.row(row).segment<3>(3 * 16).transpose() +
                                Eigen::Vector3d(0.5, 0, 0));  // beside CHEEK_L
    };
    out.segment<3>(3 * m) = (1 - s) * point(i) + s * point(j);
  }
  return out;
}

MarkerTrajectories raw_recording(const FaceMotion& motion, double rate,
                                 const std::vector<Gap>& gaps) {
  MarkerTrajectories t;
  t.names = file_names();
  t.rate_hz = rate;
  t.units = "mm";
  const auto frames = static_cast<Eigen::Index>(std::llround(motion.duration() * rate));
  t.positions.resize(frames, 3 * t.markers());
  t.residuals = Eigen::MatrixXd::Zero(frames, t.markers());
  for (Eigen::Index f = 0; f < frames; ++f) {
    const Eigen::VectorXd world = world_at(motion, static_cast<double>(f) / rate);
    for (Eigen::Index m = 0; m < t.markers(); ++m)
      t.positions.block<1, 3>(f, 3 * m) =
          10 * (volume_axes() * world.segment<3>(3 * m)).transpose();
  }
  for (const Gap& g : gaps) {
    t.positions.block(g.first, 3 * g.marker, g.frames, 3).setConstant(kNaN);
    t.residuals.block(g.first, g.marker, g.frames, 1).setConstant(kNaN);
  }
  return t;
}

// CHEEK_L (16) for 0.15 s, FOREHEAD_C (1) for 0.7 s (a long gap), HeadRig:Top for 0.1 s.
std::vector<Gap> gaps_at(double rate) {
  const auto frames = [&](double s) { return static_cast<Eigen::Index>(std::llround(s * rate)); };
  return {{16, frames(0.5), frames(0.15)},
          {1, frames(1.0), frames(0.7)},
          {33, frames(0.3), frames(0.1)}};
}

struct RawCorpus {
  CorpusManifest demo;
  std::vector<FaceMotion> motions;
};

RawCorpus write_raw_corpus(const fs::path& demo_dir, const fs::path& raw) {
  RawCorpus c;
  c.demo = read_corpus_manifest(demo_dir);
  for (const char* dir : {"motion", "audio", "labels"}) fs::create_directories(raw / dir);
  for (std::size_t i = 0; i < c.demo.utterances.size(); ++i) {
    const CorpusUtterance& u = c.demo.utterances[i];
    c.motions.push_back(read_face_motion(demo_dir / u.bvh));
    if (i == 1) {
      write_trc(raw / "motion" / (u.name + ".trc"),
                raw_recording(c.motions.back(), 100, gaps_at(100)));
    } else {
      write_c3d(raw / "motion" / (u.name + ".c3d"),
                raw_recording(c.motions.back(), 120, gaps_at(120)), {});
    }
    fs::copy_file(demo_dir / u.wav, raw / "audio" / (u.name + ".wav"));
    fs::copy_file(demo_dir / u.lab, raw / "labels" / (u.name + ".lab"));
  }
  write_file(raw / "map.json", marker_map_json());
  return c;
}

std::string import_arguments(const fs::path& raw, const fs::path& out) {
  return "corpus import --motion " + (raw / "motion").string() + " --audio " +
         (raw / "audio").string() + " --labels " + (raw / "labels").string() + " --markers " +
         (raw / "map.json").string() + " --out " + out.string();
}

// Frames (100 Hz) within 0.05 s of a gap of marker `m`, or of any gap of a stable or rigid
// marker (which moves the head fit).
bool near_gap(Eigen::Index frame, const std::vector<Gap>& gaps, double rate, int m) {
  const double t = static_cast<double>(frame) / 100;
  for (const Gap& g : gaps) {
    if (g.marker != m && g.marker != 1 && g.marker != 33) continue;
    const double start = static_cast<double>(g.first) / rate,
                 end = start + static_cast<double>(g.frames) / rate;
    if (t > start - 0.05 && t < end + 0.05) return true;
  }
  return false;
}

// The demo corpus's markers carry 0.03 cm of noise, its stable ones too, so any head pose fitted
// to them jitters from frame to frame about the generator's: the floor of what an import can
// recover is the RMS of lasyn's own world-marker path (face_motion_from_world_markers, as prepare
// reads world-space BVH) on the same markers without gaps, rig or resampling.
double world_marker_floor(const FaceMotion& motion) {
  Eigen::MatrixXd world(static_cast<Eigen::Index>(motion.frames()), 3 * kMarkerCount);
  for (Eigen::Index f = 0; f < world.rows(); ++f)
    world.row(f) =
        world_at(motion, static_cast<double>(f) / 100).head(3 * kMarkerCount).transpose();
  const FaceMotion fitted = face_motion_from_world_markers(world, 100, "floor");
  const Eigen::MatrixXd d = fitted.markers - motion.markers;
  return std::sqrt(d.array().square().sum() / static_cast<double>(d.rows() * kMarkerCount));
}

TEST(CorpusImport, GivesTheOriginalMarkersBack) {
  ScratchDir dir("corpus_import");
  ASSERT_EQ(run_command(lasyn_command("corpus --utterances 3 --out " + (dir / "demo").string()))
                .exit_code,
            0);
  const RawCorpus raw = write_raw_corpus(dir / "demo", dir / "raw");
  const auto r = run_command(lasyn_command(import_arguments(dir / "raw", dir / "imported")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::fputs(r.out.c_str(), stdout);
  const std::size_t speed_at = r.out.rfind(" s (");
  ASSERT_NE(speed_at, std::string::npos);
  const double frames_per_second = std::stod(r.out.substr(speed_at + 4));
  std::printf("import speed %.0f frames/s: %.0fx real time at 100 Hz\n", frames_per_second,
              frames_per_second / 100);

  // One thread gives the same bytes.
  const auto one =
      run_command(lasyn_command(import_arguments(dir / "raw", dir / "one") + " --threads 1"));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  for (const char* f :
       {"import.json", "bvh/laugh_001.bvh", "bvh/laugh_003.bvh", "wav/laugh_002.wav"})
    EXPECT_EQ(read_file(dir / "one" / f), read_file(dir / "imported" / f)) << f;
  for (const char* f : {"corpus.json", "import.json"})
    EXPECT_TRUE(fs::exists(dir / "imported" / f)) << f;

  const CorpusManifest imported = read_corpus_manifest(dir / "imported");
  ASSERT_EQ(imported.utterances.size(), 3u);
  EXPECT_EQ(imported.audio_rate, raw.demo.audio_rate);
  double worst_rms = 0, worst_gap = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const CorpusUtterance& u = imported.utterances[i];
    EXPECT_TRUE(fs::exists(dir / "imported" / u.wav) && fs::exists(dir / "imported" / u.lab));
    const FaceMotion got = read_face_motion(dir / "imported" / u.bvh);
    const FaceMotion& want = raw.motions[i];
    ASSERT_NEAR(static_cast<double>(got.frames()), static_cast<double>(want.frames()), 1) << u.name;
    const double rate = i == 1 ? 100 : 120;
    const std::vector<Gap> gaps = gaps_at(rate);
    double sum = 0;
    long count = 0;
    const auto frames = static_cast<Eigen::Index>(std::min(got.frames(), want.frames()) - 2);
    for (Eigen::Index f = 2; f < frames; ++f) {
      for (int m = 0; m < kMarkerCount; ++m) {
        const double e =
            (got.markers.row(f).segment<3>(3 * m) - want.markers.row(f).segment<3>(3 * m)).norm();
        if (near_gap(f, gaps, rate, m)) {
          if (m == 16 || m == 1) worst_gap = std::max(worst_gap, e);
        } else {
          sum += e * e;
          ++count;
        }
      }
    }
    const double rms = std::sqrt(sum / static_cast<double>(count));
    const double floor = world_marker_floor(want);
    std::printf(
        "%s (%s): head-frame markers away from gaps RMS %.4f cm (stable markers alone, "
        "no gaps: %.4f cm)\n",
        u.name.c_str(), i == 1 ? "TRC 100 Hz" : "C3D 120 Hz", rms, floor);
    // The head rig's two markers join the four stable ones in the fit: the pose must be better.
    EXPECT_LT(rms, floor) << u.name;
    worst_rms = std::max(worst_rms, rms);
  }
  std::printf("worst RMS away from gaps %.4f cm; worst marker error in and near gaps %.3f cm\n",
              worst_rms, worst_gap);
  EXPECT_LT(worst_rms, 0.08);
  EXPECT_LT(worst_gap, 0.3);

  const nlohmann::json report = nlohmann::json::parse(read_file(dir / "imported" / "import.json"));
  const nlohmann::json& first = report["utterances"][0];
  EXPECT_EQ(first["axes"]["up"], "z");
  EXPECT_EQ(first["axes"]["forward"], "-y");
  EXPECT_EQ(first["axes"]["up_detected"], true);
  EXPECT_EQ(first["rate"]["source_hz"], 120);
  EXPECT_EQ(first["rate"]["resampled"], true);
  EXPECT_EQ(first["units"]["file"], "mm");
  EXPECT_EQ(first["gaps"]["count"], 3);
  EXPECT_EQ(first["gaps"]["frames"], 18 + 84 + 12);
  EXPECT_EQ(first["gaps"]["long"].size(), 1u);
  EXPECT_EQ(first["gaps"]["long"][0]["marker"], "Face:FOREHEAD_C");
  EXPECT_FALSE(first["gaps"]["flagged_frames"].empty());
  EXPECT_EQ(first["markers"]["rigid"], nlohmann::json({"HeadRig:Top", "HeadRig:Side"}));
  EXPECT_EQ(first["markers"]["kept"], nlohmann::json({"Face:Extra1"}));
  // The kept marker goes into the corpus after the template's, under its own name.
  ASSERT_EQ(first["markers"]["carried"].size(), static_cast<std::size_t>(kMarkerCount + 1));
  EXPECT_EQ(first["markers"]["carried"].back(), "Face:Extra1");
  EXPECT_EQ(read_corpus_manifest(dir / "imported").markers.back(), "Face:Extra1");
  EXPECT_EQ(first["markers"]["dropped"], nlohmann::json({"Body:Chest"}));
  EXPECT_EQ(first["markers"]["unmapped"], nlohmann::json({"Mystery"}));
  EXPECT_EQ(report["utterances"][1]["rate"]["resampled"], false);

  const auto stats = run_command(lasyn_command("corpus stats " + (dir / "imported").string()));
  EXPECT_EQ(stats.exit_code, 0) << stats.err;
}

TEST(CorpusImport, UnpairedOrUnsynchronisedInputIsAOneLineErrorAndWritesNothing) {
  ScratchDir dir("corpus_import_errors");
  ASSERT_EQ(run_command(lasyn_command("corpus --utterances 1 --out " + (dir / "demo").string()))
                .exit_code,
            0);
  const RawCorpus raw = write_raw_corpus(dir / "demo", dir / "raw");
  const std::string name = raw.demo.utterances[0].name;
  const fs::path out = dir / "imported";

  fs::rename(dir / "raw" / "audio" / (name + ".wav"), dir / "away.wav");
  expect_one_line_error(run_command(lasyn_command(import_arguments(dir / "raw", out))),
                        "no audio file " + name + ".* in");
  EXPECT_FALSE(fs::exists(out));
  fs::rename(dir / "away.wav", dir / "raw" / "audio" / (name + ".wav"));

  // Half the motion: no longer as long as the audio.
  const fs::path c3d = dir / "raw" / "motion" / (name + ".c3d");
  MarkerTrajectories t = read_c3d(c3d).trajectories;
  const Eigen::Index half = t.frames() / 2;
  t.positions.conservativeResize(half, Eigen::NoChange);
  t.residuals.conservativeResize(half, Eigen::NoChange);
  write_c3d(c3d, t, {});
  expect_one_line_error(run_command(lasyn_command(import_arguments(dir / "raw", out))),
                        "audio and motion are not synchronous");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace lasyn
