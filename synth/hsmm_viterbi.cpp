#include "synth/hsmm_viterbi.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <string>

#include "core/error.hpp"

namespace lasyn {

HsmmAlignment hsmm_viterbi(const Eigen::MatrixXd& log_output,
                           const std::vector<DurationGaussian>& durations, int max_duration) {
  constexpr double kNegInf = -std::numeric_limits<double>::infinity();
  const int states = static_cast<int>(durations.size());
  const int frames = static_cast<int>(log_output.cols());
  if (states == 0 || log_output.rows() != states)
    throw Error(
        fmt::format("hsmm_viterbi: {} rows of output for {} states", log_output.rows(), states));
  const int bound = max_duration > 0 ? std::min(max_duration, frames) : frames;
  // best(b, t): frames 0..t-1 are exactly states 0..b-1; came(b, t): the duration of state
  // b - 1 on that best path.
  Eigen::MatrixXd best = Eigen::MatrixXd::Constant(states + 1, frames + 1, kNegInf);
  Eigen::MatrixXi came = Eigen::MatrixXi::Zero(states + 1, frames + 1);
  best(0, 0) = 0;
  for (int b = 1; b <= states; ++b) {
    const int s = b - 1;
    for (int t = b; t <= frames - (states - b); ++t) {
      double segment = 0;
      for (int d = 1; d <= bound && t - d >= s; ++d) {
        segment += log_output(s, t - d);
        const double score = best(s, t - d) + segment + log_duration_density(d, durations[s]);
        if (score > best(b, t)) {
          best(b, t) = score;
          came(b, t) = d;
        }
      }
    }
  }
  if (!(best(states, frames) > kNegInf))
    throw Error(
        fmt::format("hsmm_viterbi: no segmentation of {} frames over {} states has a finite score",
                    frames, states));
  HsmmAlignment alignment{best(states, frames), std::vector<int>(states)};
  for (int b = states, t = frames; b > 0; --b) {
    alignment.durations[b - 1] = came(b, t);
    t -= came(b, t);
  }
  return alignment;
}

}  // namespace lasyn
