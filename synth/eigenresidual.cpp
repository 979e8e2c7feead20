#include "synth/eigenresidual.hpp"

#include <fmt/format.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace lasyn {
namespace {

constexpr double kKernelZeroCrossings = 8;  // each side of the interpolation kernel
constexpr std::size_t kMinPeriod = 8, kMaxPeriod = 1024;
// Utterances whose partial sums are held at once: bounds memory at 16 (2 N)^2 doubles while
// giving threads work; sums are added in utterance order whatever the thread count.
constexpr std::size_t kUtterancesPerBatch = 16;

std::string utterance_error(std::size_t u, const std::string& message) {
  return fmt::format("eigenresidual: utterance {}: {}", u, message);
}

void check_utterance(const EigenresidualUtterance& utterance, std::size_t u) {
  if (!(std::isfinite(utterance.frame_period) && utterance.frame_period >= 1)) {
    throw Error(utterance_error(u, "frame period is below one sample or not finite"));
  }
  for (std::size_t n = 0; n < utterance.residual.size(); ++n) {
    if (!std::isfinite(utterance.residual[n])) {
      throw Error(utterance_error(u, fmt::format("residual sample {} is not finite", n)));
    }
  }
  for (std::size_t i = 0; i < utterance.f0.size(); ++i) {
    if (!(std::isfinite(utterance.f0[i]) && utterance.f0[i] >= 0)) {
      throw Error(utterance_error(u, fmt::format("F0 of frame {} is negative or not finite", i)));
    }
  }
  for (std::size_t k = 0; k < utterance.gcis.size(); ++k) {
    if (utterance.gcis[k] >= utterance.residual.size() ||
        (k > 0 && utterance.gcis[k] <= utterance.gcis[k - 1])) {
      throw Error(utterance_error(
          u, fmt::format("GCI {} (sample {}) is not after the previous one inside the residual", k,
                         utterance.gcis[k])));
    }
  }
}

double sinc(double x) {
  return x == 0 ? 1.0 : std::sin(std::numbers::pi * x) / (std::numbers::pi * x);
}

// r(t) band-limited to `cutoff` times the residual's Nyquist rate.
double interpolate(std::span<const double> residual, double t, double cutoff) {
  const double reach = kKernelZeroCrossings / cutoff;
  const auto first = static_cast<std::ptrdiff_t>(std::ceil(t - reach));
  const auto last = static_cast<std::ptrdiff_t>(std::floor(t + reach));
  const auto size = static_cast<std::ptrdiff_t>(residual.size());
  // Dividing by the weights' sum makes the truncated kernel's gain at 0 Hz exactly 1 (at the
  // residual's ends it also stands in for the missing samples).
  double sum = 0, weights = 0;
  for (std::ptrdiff_t k = first; k <= last; ++k) {
    const double offset = t - static_cast<double>(k);
    const double weight =
        sinc(cutoff * offset) * (0.5 + 0.5 * std::cos(std::numbers::pi * offset / reach));
    weights += weight;
    if (k >= 0 && k < size) sum += residual[k] * weight;
  }
  return sum / weights;
}

// The local period of GCI k when both neighbours agree with the F0 track; 0 otherwise.
double local_period(const EigenresidualUtterance& utterance, std::size_t k, double sample_rate,
                    double tolerance) {
  if (k == 0 || k + 1 >= utterance.gcis.size()) return 0;
  const std::size_t g = utterance.gcis[k];
  const auto frame =
      static_cast<std::size_t>(std::lround(static_cast<double>(g) / utterance.frame_period));
  if (frame >= utterance.f0.size() || utterance.f0[frame] <= 0) return 0;
  const double t0 = sample_rate / utterance.f0[frame];
  const auto d_prev = static_cast<double>(g - utterance.gcis[k - 1]);
  const auto d_next = static_cast<double>(utterance.gcis[k + 1] - g);
  if (std::abs(d_prev / t0 - 1) > tolerance || std::abs(d_next / t0 - 1) > tolerance) return 0;
  return (d_prev + d_next) / 2;
}

struct Moments {
  Eigen::MatrixXd sum;  // lower triangle of sum_k x_k x_k^T
  std::size_t frames = 0;
};

Moments utterance_moments(const EigenresidualUtterance& utterance, double sample_rate,
                          std::size_t n, double tolerance) {
  Moments moments{Eigen::MatrixXd::Zero(2 * n, 2 * n), 0};
  std::vector<Eigen::VectorXd> frames;
  for (std::size_t k = 0; k < utterance.gcis.size(); ++k) {
    const double period = local_period(utterance, k, sample_rate, tolerance);
    if (period == 0) continue;
    const std::vector<double> frame =
        normalised_residual_frame(utterance.residual, utterance.gcis[k], period, n);
    if (std::all_of(frame.begin(), frame.end(), [](double v) { return v == 0; })) continue;
    frames.push_back(Eigen::Map<const Eigen::VectorXd>(frame.data(), frame.size()));
  }
  if (frames.empty()) return moments;
  Eigen::MatrixXd stacked(2 * n, frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) stacked.col(i) = frames[i];
  moments.sum.selfadjointView<Eigen::Lower>().rankUpdate(stacked);
  moments.frames = frames.size();
  return moments;
}

Moments total_moments(std::span<const EigenresidualUtterance> utterances, double sample_rate,
                      std::size_t n, const EigenresidualOptions& options) {
  Moments total{Eigen::MatrixXd::Zero(2 * n, 2 * n), 0};
  for (std::size_t start = 0; start < utterances.size(); start += kUtterancesPerBatch) {
    const std::size_t count = std::min(kUtterancesPerBatch, utterances.size() - start);
    std::vector<Moments> batch(count);
    parallel_for(
        count,
        [&](std::size_t i) {
          batch[i] =
              utterance_moments(utterances[start + i], sample_rate, n, options.period_tolerance);
        },
        options.threads);
    for (const Moments& moments : batch) {
      total.sum += moments.sum;
      total.frames += moments.frames;
    }
  }
  return total;
}

// Unit-RMS waveform, GCI sample negative (or, were it 0, the largest-magnitude one).
std::vector<double> oriented_waveform(const Eigen::VectorXd& eigenvector, std::size_t n) {
  Eigen::Index largest = 0;
  eigenvector.cwiseAbs().maxCoeff(&largest);
  const double reference = eigenvector(static_cast<Eigen::Index>(n)) != 0
                               ? eigenvector(static_cast<Eigen::Index>(n))
                               : eigenvector(largest);
  const double scale =
      (reference > 0 ? -1.0 : 1.0) * std::sqrt(2.0 * static_cast<double>(n)) / eigenvector.norm();
  std::vector<double> waveform(2 * n);
  for (std::size_t j = 0; j < waveform.size(); ++j) {
    waveform[j] = scale * eigenvector(static_cast<Eigen::Index>(j));
  }
  return waveform;
}

}  // namespace

std::vector<double> normalised_residual_frame(std::span<const double> residual, std::size_t gci,
                                              double period, std::size_t n) {
  if (!(std::isfinite(period) && period >= 1) || n < 1) {
    throw Error(
        fmt::format("eigenresidual frame: period {:f} or size {} is out of range", period, n));
  }
  const double step = period / static_cast<double>(n);
  const double cutoff = std::min(1.0, 1 / step);
  std::vector<double> frame(2 * n);
  double energy = 0;
  for (std::size_t j = 0; j < frame.size(); ++j) {
    const double offset = static_cast<double>(j) - static_cast<double>(n);
    const double window =
        0.5 - 0.5 * std::cos(std::numbers::pi * static_cast<double>(j) / static_cast<double>(n));
    frame[j] = window * interpolate(residual, static_cast<double>(gci) + offset * step, cutoff);
    energy += frame[j] * frame[j];
  }
  if (energy == 0) return frame;
  const double scale = std::sqrt(static_cast<double>(frame.size()) / energy);
  for (double& v : frame) v *= scale;
  return frame;
}

EigenresidualFit learn_eigenresidual(std::span<const EigenresidualUtterance> utterances,
                                     double sample_rate, const EigenresidualOptions& options) {
  if (!(std::isfinite(sample_rate) && sample_rate >= 1000)) {
    throw Error("eigenresidual: sample rate is below 1000 Hz or not finite");
  }
  const double ratio = sample_rate / options.normalised_f0;
  if (!(std::isfinite(options.normalised_f0) && options.normalised_f0 > 0 &&
        std::round(ratio) >= kMinPeriod && std::round(ratio) <= kMaxPeriod)) {
    throw Error(fmt::format(
        "eigenresidual: normalised F0 {:f} Hz does not give a period of 8 to 1024 samples",
        options.normalised_f0));
  }
  if (!(options.period_tolerance > 0 && options.period_tolerance < 1)) {
    throw Error(fmt::format("eigenresidual: period tolerance {:f} is outside (0, 1)",
                            options.period_tolerance));
  }
  for (std::size_t u = 0; u < utterances.size(); ++u) check_utterance(utterances[u], u);
  const auto n = static_cast<std::size_t>(std::round(ratio));

  const Moments moments = total_moments(utterances, sample_rate, n, options);
  if (moments.frames == 0) {
    throw Error("eigenresidual: no GCI has neighbours consistent with the F0 track");
  }
  const Eigen::MatrixXd second_moment = moments.sum / static_cast<double>(moments.frames);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(second_moment);
  if (solver.info() != Eigen::Success) throw Error("eigenresidual: eigensolver failed");
  const Eigen::Index top = second_moment.rows() - 1;  // eigenvalues ascend

  EigenresidualFit fit;
  fit.eigenresidual.sample_rate = sample_rate;
  fit.eigenresidual.normalised_f0 = sample_rate / static_cast<double>(n);
  fit.eigenresidual.waveform = oriented_waveform(solver.eigenvectors().col(top), n);
  fit.explained_variance = solver.eigenvalues()(top) / solver.eigenvalues().sum();
  fit.frames = moments.frames;
  for (const auto& utterance : utterances) fit.gcis += utterance.gcis.size();
  return fit;
}

}  // namespace lasyn
