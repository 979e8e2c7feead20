#include "corpus/demo/head_motion.hpp"

#include <array>

namespace lasyn {
namespace {

// The six pose channels as curves: translation x y z (cm), rotation x y z (degrees).
using PoseCurves = std::array<std::vector<double>, 6>;
enum Channel { kTx, kTy, kTz, kPitch, kYaw, kRoll };

double mean_intensity(const LaughPlan& plan, const PlannedBout& bout) {
  double sum = 0;
  int count = 0;
  for (int j = bout.first_syllable; j < bout.first_syllable + bout.syllable_count; ++j) {
    if (j < 0 || j >= static_cast<int>(plan.syllables.size())) continue;
    sum += plan.syllables[j].intensity;
    ++count;
  }
  return count > 0 ? sum / count : 0.0;
}

// Where the subject sits this time and how the head wanders: a few degrees and about a
// centimetre over seconds.
void add_posture(const FrameGrid& grid, PoseCurves& pose, Rng& rng) {
  struct Wander {
    double offset_sd, drift_sd, tau;
  };
  constexpr std::array<Wander, 6> kWander{{
      {1.0, 0.4, 1.5},   // x, cm
      {0.5, 0.25, 1.5},  // y
      {1.0, 0.5, 2.0},   // z
      {2.0, 1.2, 2.0},   // pitch, degrees
      {3.0, 1.8, 2.5},   // yaw
      {1.5, 0.8, 2.5},   // roll
  }};
  for (int c = 0; c < 6; ++c) {
    const double offset = rng.normal(0.0, kWander[c].offset_sd);
    const std::vector<double> drift = random_drift(grid, kWander[c].tau, kWander[c].drift_sd, rng);
    for (int i = 0; i < grid.frames; ++i) pose[c][i] += offset + drift[i];
  }
  for (double& y : pose[kTy]) y += 160.0;
}

// Thrown back at the onset, with a short lag; leaning forward builds up slowly over an intense
// bout and so takes over later in it; some roll and turn while the bout lasts.
void add_bouts(const LaughPlan& plan, const FrameGrid& grid, PoseCurves& pose, Rng& rng) {
  std::vector<double> back = grid.zeros(), lean = grid.zeros(), roll = grid.zeros(),
                      yaw = grid.zeros();
  for (const PlannedBout& bout : plan.bouts) {
    const double intensity = mean_intensity(plan, bout);
    add_plateau(grid, back, bout.start, bout.end, 0.3, rng.uniform(3.0, 6.0) * intensity);
    add_plateau(grid, lean, bout.start, bout.end, 0.5, intensity);
    add_plateau(grid, roll, bout.start, bout.end, 0.6, rng.normal(0.0, 1.5));
    add_plateau(grid, yaw, bout.start, bout.end, 0.6, rng.normal(0.0, 2.0));
  }
  low_pass(grid, back, 0.2);
  low_pass(grid, lean, 1.2);
  low_pass(grid, roll, 0.5);
  low_pass(grid, yaw, 0.5);
  const double lean_cm = rng.uniform(0.8, 2.0), lean_deg = rng.uniform(1.0, 3.0);
  for (int i = 0; i < grid.frames; ++i) {
    pose[kPitch][i] += lean_deg * lean[i] - back[i];
    pose[kTz][i] += lean_cm * lean[i];
    pose[kTy][i] -= 0.3 * lean_cm * lean[i];
    pose[kRoll][i] += roll[i];
    pose[kYaw][i] += yaw[i];
  }
}

// A forward nod and a small drop of the head ~50 ms after each nucleus: the trunk's response to
// the burst of air.
void add_nods(const LaughPlan& plan, const FrameGrid& grid, PoseCurves& pose, Rng& rng) {
  constexpr double kLag = 0.05, kHalfWidth = 0.08, kDropPerDegree = 0.08;
  std::vector<double> nods = grid.zeros();
  const double depth = rng.uniform(1.0, 3.0);
  for (const PlannedSyllable& s : plan.syllables) {
    const double amplitude = depth * s.intensity * (s.voiced ? 1.0 : 0.7) * rng.uniform(0.8, 1.2);
    const double centre = 0.5 * (s.nucleus_start + s.nucleus_end) + kLag;
    add_bump(grid, nods, centre, kHalfWidth, kHalfWidth, amplitude);
  }
  for (int i = 0; i < grid.frames; ++i) {
    pose[kPitch][i] += nods[i];
    pose[kTy][i] -= kDropPerDegree * nods[i];
  }
}

}  // namespace

std::vector<HeadPose> plan_head_motion(const LaughPlan& plan, const FrameGrid& grid, Rng& rng) {
  PoseCurves pose;
  for (auto& channel : pose) channel = grid.zeros();
  Rng posture_rng = rng.fork(1), bout_rng = rng.fork(2), nod_rng = rng.fork(3);
  add_posture(grid, pose, posture_rng);
  add_bouts(plan, grid, pose, bout_rng);
  add_nods(plan, grid, pose, nod_rng);
  std::vector<HeadPose> head(grid.frames);
  for (int i = 0; i < grid.frames; ++i) {
    head[i].translation << pose[kTx][i], pose[kTy][i], pose[kTz][i];
    head[i].rotation_deg << pose[kPitch][i], pose[kYaw][i], pose[kRoll][i];
  }
  return head;
}

}  // namespace lasyn
