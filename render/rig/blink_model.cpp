#include "render/rig/blink_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {

BlinkModel::BlinkModel(const SceneBlinks& blinks, double seconds) : duration_(blinks.duration) {
  if (!(std::isfinite(seconds) && seconds >= 0)) {
    throw Error(fmt::format("blink model: duration of the take {} s is not a time", seconds));
  }
  if (!(std::isfinite(blinks.mean_interval) && blinks.duration > 0 &&
        blinks.duration < blinks.mean_interval)) {
    throw Error(fmt::format("blink model: need 0 < duration ({} s) < mean_interval ({} s)",
                            blinks.duration, blinks.mean_interval));
  }
  if (!blinks.enabled) return;
  const double refractory =
      std::min(blinks.duration + kRefractory, (blinks.duration + blinks.mean_interval) / 2);
  Rng rng(blinks.seed);
  const auto interval = [&] {
    return refractory + rng.lognormal_mean_cv(blinks.mean_interval - refractory, kExcessCv);
  };
  for (double t = rng.uniform() * interval(); t < seconds; t += interval()) onsets_.push_back(t);
}

double BlinkModel::closure(double t) const {
  const auto after = std::upper_bound(onsets_.begin(), onsets_.end(), t);
  if (after == onsets_.begin()) return 0.0;
  const double u = (t - *(after - 1)) / duration_;
  if (u >= 1.0) return 0.0;
  const double half_pi = std::numbers::pi / 2;
  if (u < kClosingShare) return std::pow(std::sin(half_pi * u / kClosingShare), 2);
  return std::pow(std::cos(half_pi * (u - kClosingShare) / (1 - kClosingShare)), 2);
}

}  // namespace lasyn
