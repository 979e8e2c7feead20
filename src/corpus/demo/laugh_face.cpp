#include "corpus/demo/laugh_face.hpp"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "corpus/demo/action_curves.hpp"
#include "corpus/demo/face_actions.hpp"
#include "corpus/demo/head_motion.hpp"
#include "corpus/demo/motion_curves.hpp"
#include "face/marker_set.hpp"

namespace lasyn {
namespace {

constexpr double kFrameRate = 100.0;
// An hour of motion is already 285 MB of markers; longer plans are mistakes, not laughs.
constexpr double kMaxDuration = 3600.0;
// Segment boundaries lie on the 10 ms grid; anything closer than this is the same instant.
constexpr double kTimeTolerance = 1e-6;

class PlanChecker {
 public:
  explicit PlanChecker(const LaughPlan& plan) : plan_(plan) {}

  void require(bool ok, const std::string& message) const {
    if (!ok) throw Error("laugh plan '" + plan_.name + "'", message);
  }
  void time(double t, const std::string& what) const {
    require(std::isfinite(t) && t >= 0 && t <= plan_.duration + kTimeTolerance,
            fmt::format("{} at {} s lies outside [0, {}] s", what, t, plan_.duration));
  }
  void span(double start, double end, const std::string& what) const {
    time(start, what + " start");
    time(end, what + " end");
    require(start <= end,
            fmt::format("{} ends at {} s before it starts at {} s", what, end, start));
  }
  void level(double value, double high, const std::string& what) const {
    require(std::isfinite(value) && value >= 0 && value <= high,
            fmt::format("{} {} is outside [0, {}]", what, value, high));
  }

 private:
  const LaughPlan& plan_;
};

void check_plan(const LaughPlan& plan, const LaughFaceOptions& options) {
  const PlanChecker check(plan);
  check.require(std::isfinite(plan.duration) && plan.duration >= 0 && plan.duration <= kMaxDuration,
                fmt::format("duration {} s is outside [0, {}] s", plan.duration, kMaxDuration));
  check.level(plan.smile, 1.0, "smile");
  check.require(
      std::isfinite(options.marker_noise_cm) && options.marker_noise_cm >= 0,
      fmt::format("marker noise {} cm is not a standard deviation", options.marker_noise_cm));
  for (std::size_t k = 0; k < plan.visual.size(); ++k) {
    const VisualSegment& segment = plan.visual[k];
    check.span(segment.start, segment.end, fmt::format("visual segment {}", k));
    if (k > 0) {
      check.require(std::abs(segment.start - plan.visual[k - 1].end) < kTimeTolerance,
                    fmt::format("visual segment {} starts at {} s, not where segment {} ends", k,
                                segment.start, k - 1));
    }
  }
  for (std::size_t j = 0; j < plan.syllables.size(); ++j) {
    const PlannedSyllable& s = plan.syllables[j];
    check.span(s.start, s.end, fmt::format("syllable {}", j));
    check.span(s.nucleus_start, s.nucleus_end, fmt::format("syllable {} nucleus", j));
    check.level(s.intensity, 1.0, fmt::format("syllable {} intensity", j));
  }
  for (std::size_t b = 0; b < plan.bouts.size(); ++b) {
    const PlannedBout& bout = plan.bouts[b];
    check.span(bout.start, bout.end, fmt::format("bout {}", b));
    if (bout.inhalation) {
      check.span(bout.inhale_start, bout.inhale_end, fmt::format("bout {} inhalation", b));
    }
  }
}

// The actor's resting face today: the template, with every skin marker a few hundredths of a
// centimetre off (he never sits with exactly the same face); the skull markers stay put, since
// the head pose is estimated from them.
Eigen::VectorXd rest_face(Rng& rng) {
  Eigen::VectorXd face = neutral_template();
  const auto& markers = marker_set();
  for (int i = 0; i < kMarkerCount; ++i) {
    if (markers[i].stable) continue;
    for (int d = 0; d < 3; ++d) face[3 * i + d] += rng.normal(0.0, 0.02);
  }
  return face;
}

}  // namespace

FaceMotion synthesize_laugh_face(const LaughPlan& plan, Rng& rng, const LaughFaceOptions& options) {
  check_plan(plan, options);
  const FrameGrid grid = FrameGrid::of(plan.duration, kFrameRate);
  // One draw seeds independent streams, so that (say) one more blink never shifts the noise.
  const Rng local(rng.next_u64());
  Rng action_rng = local.fork(1), curve_rng = local.fork(2), head_rng = local.fork(3),
      rest_rng = local.fork(4), noise_rng = local.fork(5);
  const FaceActions actions = vary_face_actions(typical_face_actions(), action_rng);
  const ActionCurves curves = plan_action_curves(plan, grid, curve_rng);
  const Eigen::VectorXd rest = rest_face(rest_rng);

  FaceMotion motion;
  motion.frame_rate = kFrameRate;
  motion.head = plan_head_motion(plan, grid, head_rng);
  motion.markers.resize(grid.frames, 3 * kMarkerCount);
  Eigen::VectorXd face(3 * kMarkerCount);
  for (int i = 0; i < grid.frames; ++i) {
    face = rest;
    apply_actions(actions, curves.at(i), face);
    if (options.marker_noise_cm > 0) {
      for (double& value : face) value += options.marker_noise_cm * noise_rng.normal();
    }
    motion.markers.row(i) = face.transpose();
  }
  return motion;
}

}  // namespace lasyn
