#pragma once

// Eye blinks where the markers cannot see the eyelids: a seeded renewal process of blink
// onsets and a lid-closure curve per blink.
//
// Intervals between onsets are a refractory minimum plus a log-normal excess:
//   interval = r + LogNormal(mean = mean_interval - r, cv = kExcessCv),
//   r = min(duration + kRefractory, (duration + mean_interval) / 2),
// so the mean interval is the scene's and blinks never overlap (spontaneous blink intervals
// are right-skewed, a few seconds on average, rarely under half a second). The first onset is
// a uniform fraction of a first interval, as if the process had been running before t = 0.
// Within a blink, u = (t - onset) / duration in [0, 1): the lid closes quickly and reopens
// more slowly,
//   closure = sin^2(pi/2 u / kClosingShare)                 for u < kClosingShare,
//   closure = cos^2(pi/2 (u - kClosingShare) / (1 - kClosingShare))   after,
// which is 1 (shut) at u = kClosingShare and 0 between blinks.
#include <vector>

#include "formats/scene_file.hpp"

namespace lasyn {

class BlinkModel {
 public:
  static constexpr double kRefractory = 0.3;  // s beyond the blink itself
  static constexpr double kExcessCv = 0.7;
  static constexpr double kClosingShare = 1.0 / 3.0;

  // Onsets over [0, seconds). No blinks when the scene disables them. Throws Error unless
  // seconds >= 0 and 0 < duration < mean_interval, all finite.
  BlinkModel(const SceneBlinks& blinks, double seconds);

  // Lid closure at time t (s): 0 open .. 1 shut.
  double closure(double t) const;

  const std::vector<double>& onsets() const { return onsets_; }

 private:
  double duration_;
  std::vector<double> onsets_;
};

}  // namespace lasyn
