#include "synth/hsmm_forward_backward.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>

#include "core/error.hpp"

namespace lasyn {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
const std::string kWhere = "hsmm_forward_backward: ";

// Boundary b (0..S) is the frame at which state b starts (state b - 1 ends just before it);
// boundary 0 is always at frame 0 and boundary S at frame T. The band keeps only the frames
// where a boundary can fall: the b states before it need between b and b * D frames, the
// S - b states after it the same with S - b.
struct Band {
  int states = 0;
  int frames = 0;
  int max_duration = 0;
  const std::vector<std::pair<int, int>>* windows = nullptr;  // HsmmOptions::boundary_windows
  // In 64 bits, as b * D can exceed int for long utterances without a bound.
  int lo(int b) const {
    const std::int64_t band =
        std::max<std::int64_t>(b, frames - static_cast<std::int64_t>(states - b) * max_duration);
    return static_cast<int>(windows->empty() ? band
                                             : std::max<std::int64_t>(band, (*windows)[b].first));
  }
  int hi(int b) const {
    const std::int64_t band =
        std::min<std::int64_t>(static_cast<std::int64_t>(b) * max_duration, frames - (states - b));
    return static_cast<int>(windows->empty() ? band
                                             : std::min<std::int64_t>(band, (*windows)[b].second));
  }
};

// log(sum(exp(x))) over terms added one at a time, stable: the sum is kept relative to the
// largest term so far. -infinity for no terms or only impossible ones.
class LogSum {
 public:
  void add(double x) {
    if (x <= top_) {
      if (x > kNegInf) sum_ += std::exp(x - top_);
      return;
    }
    sum_ = sum_ * std::exp(top_ - x) + 1;  // exp(-inf) = 0 for the first term
    top_ = x;
  }
  double value() const { return top_ == kNegInf ? kNegInf : top_ + std::log(sum_); }

 private:
  double top_ = kNegInf;
  double sum_ = 0;
};

void validate(const Eigen::MatrixXd& log_output, const std::vector<DurationGaussian>& durations,
              const HsmmOptions& options) {
  if (durations.empty()) throw Error(kWhere + "no states");
  if (static_cast<std::size_t>(log_output.rows()) != durations.size()) {
    throw Error(fmt::format("{}log output probabilities have {} rows for {} states", kWhere,
                            log_output.rows(), durations.size()));
  }
  if (!options.boundary_windows.empty() &&
      options.boundary_windows.size() != durations.size() + 1) {
    throw Error(
        fmt::format("{}{} boundary windows for {} states (need one per state and one for the end)",
                    kWhere, options.boundary_windows.size(), durations.size()));
  }
  if (options.max_duration < 0) {
    throw Error(fmt::format("{}negative maximum duration {}", kWhere, options.max_duration));
  }
  for (std::size_t s = 0; s < durations.size(); ++s) {
    const DurationGaussian& g = durations[s];
    if (!std::isfinite(g.mean) || !std::isfinite(g.variance) || g.variance <= 0) {
      throw Error(
          fmt::format("{}state {}: duration mean {:f}, variance {:f} (need finite values and a "
                      "positive variance)",
                      kWhere, s + 1, g.mean, g.variance));
    }
  }
  for (Eigen::Index t = 0; t < log_output.cols(); ++t) {
    for (Eigen::Index s = 0; s < log_output.rows(); ++s) {
      const double x = log_output(s, t);
      if (std::isnan(x) || x == std::numeric_limits<double>::infinity()) {
        throw Error(fmt::format("{}state {}, frame {}: log output probability is {:f}", kWhere,
                                s + 1, t + 1, x));
      }
    }
  }
}

void check_feasible(int states, int frames, int bound) {
  if (frames < states) {
    throw Error(fmt::format(
        "{}{} frames are fewer than the {} states, each of which needs at least one frame", kWhere,
        frames, states));
  }
  if (static_cast<std::int64_t>(frames) > static_cast<std::int64_t>(states) * bound) {
    throw Error(
        fmt::format("{}{} frames exceed what {} states of at most {} frames each can cover ({})",
                    kWhere, frames, states, bound, static_cast<std::int64_t>(states) * bound));
  }
}

// S x D table of log p_s(d), column d - 1.
Eigen::MatrixXd log_duration_table(const std::vector<DurationGaussian>& durations, int d_max) {
  Eigen::MatrixXd table(static_cast<Eigen::Index>(durations.size()), d_max);
  for (std::size_t s = 0; s < durations.size(); ++s) {
    for (int d = 1; d <= d_max; ++d) table(s, d - 1) = log_duration_density(d, durations[s]);
  }
  return table;
}

// Segment scores are running sums of log b over the segment, grown one frame per duration
// step, instead of differences of cumulative sums: same O(S T D) cost, but no cancellation on
// long utterances (cumulative sums reach -1e5 and more) and -infinity frames need no special
// case (a difference of two -infinity prefix sums would be NaN).

// forward(b, t) = log P(frames 0..t-1 are exactly states 0..b-1).
Eigen::MatrixXd forward_pass(const Eigen::MatrixXd& log_output, const Eigen::MatrixXd& log_dur,
                             const Band& band) {
  Eigen::MatrixXd forward = Eigen::MatrixXd::Constant(band.states + 1, band.frames + 1, kNegInf);
  forward(0, 0) = 0;
  for (int b = 1; b <= band.states; ++b) {
    const int s = b - 1;
    for (int t = band.lo(b); t <= band.hi(b); ++t) {
      LogSum sum;
      double segment = 0;
      for (int d = 1; d <= band.max_duration && t - d >= band.lo(s); ++d) {
        const int start = t - d;
        segment += log_output(s, start);
        if (start <= band.hi(s)) sum.add(forward(s, start) + segment + log_dur(s, d - 1));
      }
      forward(b, t) = sum.value();
    }
  }
  return forward;
}

// backward(b, t) = log P(frames t..T-1 are exactly states b..S-1).
Eigen::MatrixXd backward_pass(const Eigen::MatrixXd& log_output, const Eigen::MatrixXd& log_dur,
                              const Band& band) {
  Eigen::MatrixXd backward = Eigen::MatrixXd::Constant(band.states + 1, band.frames + 1, kNegInf);
  backward(band.states, band.frames) = 0;
  for (int b = band.states - 1; b >= 0; --b) {
    for (int t = band.lo(b); t <= band.hi(b); ++t) {
      LogSum sum;
      double segment = 0;
      for (int d = 1; d <= band.max_duration && t + d <= band.hi(b + 1); ++d) {
        segment += log_output(b, t + d - 1);
        if (t + d >= band.lo(b + 1)) sum.add(segment + log_dur(b, d - 1) + backward(b + 1, t + d));
      }
      backward(b, t) = sum.value();
    }
  }
  return backward;
}

// P(state s lasts d | O) summed over where it starts.
Eigen::MatrixXd duration_posteriors(const Eigen::MatrixXd& log_output,
                                    const Eigen::MatrixXd& log_dur, const Eigen::MatrixXd& forward,
                                    const Eigen::MatrixXd& backward, double log_likelihood,
                                    const Band& band) {
  Eigen::MatrixXd posterior = Eigen::MatrixXd::Zero(band.states, band.max_duration);
  for (int s = 0; s < band.states; ++s) {
    for (int t = band.lo(s); t <= band.hi(s); ++t) {
      double segment = 0;
      for (int d = 1; d <= band.max_duration && t + d <= band.hi(s + 1); ++d) {
        segment += log_output(s, t + d - 1);
        if (t + d < band.lo(s + 1)) continue;
        posterior(s, d - 1) += std::exp(forward(s, t) + segment + log_dur(s, d - 1) +
                                        backward(s + 1, t + d) - log_likelihood);
      }
    }
  }
  return posterior;
}

// Frame t is in state s exactly when boundary s <= t < boundary s + 1, so
// gamma_s(t) = P(boundary s <= t) - P(boundary s + 1 <= t): O(S T) from the boundary
// posteriors, where summing segment posteriors frame by frame would cost O(S T D^2). The
// difference is exact up to rounding (absolute error ~1e-16); it is clamped at 0 so that
// rounding never yields a negative probability.
Eigen::MatrixXd occupancies(const Eigen::MatrixXd& forward, const Eigen::MatrixXd& backward,
                            double log_likelihood, const Band& band) {
  // at_or_before(b, t) = P(boundary b <= t), t = 0..T-1; boundary S (= T) never is.
  Eigen::MatrixXd at_or_before = Eigen::MatrixXd::Zero(band.states + 1, band.frames);
  for (int b = 0; b < band.states; ++b) {
    double cumulative = 0;
    for (int t = 0; t < band.frames; ++t) {
      if (t >= band.lo(b) && t <= band.hi(b)) {
        cumulative += std::exp(forward(b, t) + backward(b, t) - log_likelihood);
      }
      at_or_before(b, t) = cumulative;
    }
  }
  Eigen::MatrixXd gamma(band.states, band.frames);
  for (int s = 0; s < band.states; ++s) {
    for (int t = 0; t < band.frames; ++t) {
      gamma(s, t) = std::max(0.0, at_or_before(s, t) - at_or_before(s + 1, t));
    }
  }
  return gamma;
}

std::vector<DurationStatistics> duration_statistics(const Eigen::MatrixXd& posterior) {
  std::vector<DurationStatistics> stats(static_cast<std::size_t>(posterior.rows()));
  for (Eigen::Index s = 0; s < posterior.rows(); ++s) {
    for (Eigen::Index i = 0; i < posterior.cols(); ++i) {
      const double d = static_cast<double>(i + 1);
      const double p = posterior(s, i);
      stats[s].count += p;
      stats[s].sum_d += p * d;
      stats[s].sum_d2 += p * d * d;
    }
  }
  return stats;
}

}  // namespace

DurationStatistics& DurationStatistics::operator+=(const DurationStatistics& other) {
  count += other.count;
  sum_d += other.sum_d;
  sum_d2 += other.sum_d2;
  return *this;
}

double DurationStatistics::mean() const {
  if (count <= 0) throw Error(kWhere + "duration mean of a state never visited (count 0)");
  return sum_d / count;
}

double DurationStatistics::variance() const {
  const double m = mean();
  return sum_d2 / count - m * m;
}

double log_duration_density(int d, const DurationGaussian& duration) {
  const double diff = d - duration.mean;
  return -0.5 *
         (std::log(2 * std::numbers::pi * duration.variance) + diff * diff / duration.variance);
}

HsmmPosteriors hsmm_forward_backward(const Eigen::MatrixXd& log_output,
                                     const std::vector<DurationGaussian>& durations,
                                     const HsmmOptions& options) {
  validate(log_output, durations, options);
  const int states = static_cast<int>(durations.size());
  const int frames = static_cast<int>(log_output.cols());
  const int bound = options.max_duration == 0 ? frames : options.max_duration;
  check_feasible(states, frames, bound);

  const Band band{states, frames, std::min(bound, frames - states + 1), &options.boundary_windows};
  const Eigen::MatrixXd log_dur = log_duration_table(durations, band.max_duration);
  const Eigen::MatrixXd forward = forward_pass(log_output, log_dur, band);
  const Eigen::MatrixXd backward = backward_pass(log_output, log_dur, band);

  HsmmPosteriors result;
  result.log_likelihood = forward(states, frames);
  if (result.log_likelihood == kNegInf) {
    throw Error(
        fmt::format("{}every segmentation of the {} frames over the {} states has zero probability",
                    kWhere, frames, states));
  }
  result.occupancy = occupancies(forward, backward, result.log_likelihood, band);
  result.duration_posterior =
      duration_posteriors(log_output, log_dur, forward, backward, result.log_likelihood, band);
  result.durations = duration_statistics(result.duration_posterior);
  return result;
}

}  // namespace lasyn
