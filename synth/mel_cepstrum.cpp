#include "synth/mel_cepstrum.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "core/error.hpp"

namespace lasyn {
namespace {

constexpr const char* kWhere = "mel_cepstrum";

bool is_power_of_two(int n) { return n > 0 && std::has_single_bit(static_cast<unsigned>(n)); }

void check_options(const MelCepstrumOptions& o) {
  if (o.order < 0) throw Error(kWhere, fmt::format("order {} is negative", o.order));
  if (!std::isfinite(o.alpha) || std::abs(o.alpha) >= 1)
    throw Error(kWhere, fmt::format("alpha {} is not in (-1, 1)", o.alpha));
  if (o.fft_length != 0 && !is_power_of_two(o.fft_length))
    throw Error(kWhere, fmt::format("FFT length {} is not a power of two", o.fft_length));
  if (o.fft_length != 0 && o.order >= o.fft_length / 2)
    throw Error(kWhere,
                fmt::format("order {} is not below half the FFT length {}", o.order, o.fft_length));
  if (o.min_iterations < 0 || o.max_iterations < 0)
    throw Error(kWhere, fmt::format("iteration limits {}..{} are negative", o.min_iterations,
                                    o.max_iterations));
  if (!std::isfinite(o.threshold) || o.threshold < 0)
    throw Error(kWhere, fmt::format("threshold {} is not a finite value >= 0", o.threshold));
  if (!std::isfinite(o.small_value) || o.small_value < 0)
    throw Error(kWhere, fmt::format("small value {} is not a finite value >= 0", o.small_value));
}

// Frequency transformation of a minimum-phase sequence (SPTK's freqt): the coefficients, up to
// `order`, of the same log spectrum expanded in powers of the all-pass z~^-1 instead of z^-1.
// Feeding the coefficients through the all-pass chain from the last to the first is Oppenheim's
// recursion; the -alpha transform undoes the +alpha one.
std::vector<double> frequency_transform(std::span<const double> in, std::size_t order,
                                        double alpha) {
  const double beta = 1 - alpha * alpha;
  std::vector<double> g(order + 1, 0.0), previous(order + 1);
  for (std::size_t i = in.size(); i-- > 0;) {
    previous.swap(g);
    g[0] = in[i] + alpha * previous[0];
    if (order >= 1) g[1] = beta * previous[0] + alpha * previous[1];
    for (std::size_t j = 2; j <= order; ++j)
      g[j] = previous[j - 1] + alpha * (previous[j] - g[j - 1]);
  }
  return g;
}

// The warped autocorrelation r(0..order) (SPTK's frqtr): the same all-pass chain without the
// first stage's scaling, which turns an autocorrelation on the linear frequency axis into the
// one the Newton-Raphson normal equations need on the warped axis.
std::vector<double> warped_autocorrelation(std::span<const double> in, std::size_t order,
                                           double alpha) {
  std::vector<double> g(order + 1, 0.0), previous(order + 1);
  for (std::size_t i = in.size(); i-- > 0;) {
    previous.swap(g);
    g[0] = in[i];
    for (std::size_t j = 1; j <= order; ++j)
      g[j] = previous[j - 1] + alpha * (previous[j] - g[j - 1]);
  }
  return g;
}

}  // namespace

MelCepstrumAnalyzer::MelCepstrumAnalyzer(MelCepstrumOptions options) : options_(options) {
  check_options(options_);
}

void MelCepstrumAnalyzer::prepare(std::size_t n) {
  if (fft_ && fft_->size() == n) return;
  fft_.emplace(n);
  buffer_.resize(n);
}

MelCepstrumResult MelCepstrumAnalyzer::analyse(std::span<const double> frame) {
  if (frame.empty()) throw Error(kWhere, "empty frame");
  std::size_t n = static_cast<std::size_t>(options_.fft_length);
  if (n == 0) {
    n = std::max<std::size_t>(std::bit_ceil(frame.size()), 2);
    while (static_cast<std::size_t>(options_.order) >= n / 2) n *= 2;
  }
  if (frame.size() > n)
    throw Error(kWhere, fmt::format("frame of {} samples is longer than the FFT length {}",
                                    frame.size(), n));
  for (std::size_t i = 0; i < frame.size(); ++i)
    if (!std::isfinite(frame[i]))
      throw Error(kWhere, fmt::format("frame sample {} is not finite", i));
  prepare(n);

  // Periodogram, plus mcep's small value.
  std::fill(buffer_.begin(), buffer_.end(), 0.0);
  std::copy(frame.begin(), frame.end(), buffer_.begin());
  fft_->forward(buffer_);
  std::vector<double> periodogram(n);
  for (std::size_t k = 0; k < n; ++k) periodogram[k] = std::norm(buffer_[k]) + options_.small_value;
  return fit(periodogram);
}

MelCepstrumResult MelCepstrumAnalyzer::analyse_power_spectrum(std::span<const double> power) {
  if (power.size() < 2)
    throw Error(kWhere, fmt::format("power spectrum of {} bins (at least 2)", power.size()));
  const std::size_t n = 2 * (power.size() - 1);
  if (!std::has_single_bit(n) ||
      (options_.fft_length != 0 && n != static_cast<std::size_t>(options_.fft_length)))
    throw Error(kWhere,
                fmt::format("power spectrum of {} bins is not FFT length / 2 + 1 for a "
                            "power-of-two FFT length{}",
                            power.size(),
                            options_.fft_length == 0 ? std::string()
                                                     : fmt::format(" of {}", options_.fft_length)));
  if (static_cast<std::size_t>(options_.order) >= n / 2)
    throw Error(kWhere,
                fmt::format("order {} is not below half the FFT length {}", options_.order, n));
  for (std::size_t k = 0; k < power.size(); ++k)
    if (!std::isfinite(power[k]) || power[k] < 0)
      throw Error(kWhere, fmt::format("power spectrum bin {} is {}", k, power[k]));
  prepare(n);
  // The negative frequencies mirror the positive ones, as mcep -q 4 fills them.
  std::vector<double> periodogram(n);
  for (std::size_t k = 0; k <= n / 2; ++k) periodogram[k] = power[k] + options_.small_value;
  for (std::size_t k = 1; k < n / 2; ++k) periodogram[n - k] = periodogram[k];
  return fit(periodogram);
}

MelCepstrumResult MelCepstrumAnalyzer::fit(const std::vector<double>& periodogram) {
  const std::size_t n = fft_->size();
  const auto m = static_cast<std::size_t>(options_.order);
  const double alpha = options_.alpha;
  const std::size_t half = n / 2;
  for (std::size_t k = 0; k < n; ++k)
    if (!(periodogram[k] > 0) || !std::isfinite(periodogram[k]))
      throw Error(kWhere, fmt::format("periodogram bin {} is {} (a small value > 0 floors it)", k,
                                      periodogram[k]));
  std::vector<double> cepstrum(half + 1);

  // Start: the frame's own cepstrum, halved at 0 and N/2 to make it the minimum-phase one of
  // |X| (from the real cepstrum of |X|^2), warped to the mel axis.
  for (std::size_t k = 0; k < n; ++k) buffer_[k] = std::log(periodogram[k]);
  fft_->forward(buffer_);
  for (std::size_t i = 0; i <= half; ++i) cepstrum[i] = buffer_[i].real() / static_cast<double>(n);
  cepstrum[0] /= 2;
  cepstrum[half] /= 2;
  MelCepstrumResult result;
  result.coefficients = frequency_transform(cepstrum, m, alpha);
  // mcep compares the first tested r(0) with this (not an r(0) at all), so must we.
  double previous = cepstrum[0];

  std::vector<double> alpha_powers(m + 1, 1.0);
  for (std::size_t i = 1; i <= m; ++i) alpha_powers[i] = -alpha * alpha_powers[i - 1];
  Eigen::MatrixXd normal(m + 1, m + 1);
  Eigen::VectorXd gradient(m + 1);
  std::vector<double> autocorrelation(half + 1);

  for (int j = 1; j <= options_.max_iterations; ++j) {
    // log |H| of the current estimate on the DFT grid, from its linear-axis cepstrum.
    const std::vector<double> linear = frequency_transform(result.coefficients, half, -alpha);
    std::fill(buffer_.begin(), buffer_.end(), 0.0);
    std::copy(linear.begin(), linear.end(), buffer_.begin());
    fft_->forward(buffer_);
    for (std::size_t k = 0; k < n; ++k)
      buffer_[k] = periodogram[k] / std::exp(2 * buffer_[k].real());
    fft_->forward(buffer_);
    for (std::size_t i = 0; i <= half; ++i)
      autocorrelation[i] = buffer_[i].real() / static_cast<double>(n);
    const std::vector<double> r = warped_autocorrelation(autocorrelation, 2 * m, alpha);

    if (j >= options_.min_iterations) {
      if (std::abs((r[0] - previous) / r[0]) < options_.threshold) {
        result.converged = true;
        break;
      }
      previous = r[0];
    }
    // Newton step: (Toeplitz r(|i-j|) + Hankel r(i+j)) d = r - (-alpha)^i.
    for (std::size_t a = 0; a <= m; ++a) {
      gradient(static_cast<Eigen::Index>(a)) = r[a] - alpha_powers[a];
      for (std::size_t b = 0; b <= m; ++b)
        normal(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) =
            r[a > b ? a - b : b - a] + r[a + b];
    }
    const Eigen::LLT<Eigen::MatrixXd> cholesky(normal);
    if (cholesky.info() != Eigen::Success)
      throw Error(kWhere, fmt::format("normal matrix not positive definite at iteration {}", j));
    const Eigen::VectorXd step = cholesky.solve(gradient);
    for (std::size_t i = 0; i <= m; ++i)
      result.coefficients[i] += step(static_cast<Eigen::Index>(i));
    result.iterations = j;
  }
  for (std::size_t i = 0; i <= m; ++i)
    if (!std::isfinite(result.coefficients[i]))
      throw Error(kWhere, fmt::format("coefficient {} is not finite", i));
  return result;
}

std::vector<double> mel_cepstrum(std::span<const double> windowed_frame,
                                 const MelCepstrumOptions& options) {
  return MelCepstrumAnalyzer(options).analyse(windowed_frame).coefficients;
}

std::vector<double> sptk_window(std::size_t length, SptkWindow type,
                                WindowNormalisation normalisation) {
  if (length < 2) throw Error("sptk_window", fmt::format("length {} is below 2", length));
  std::vector<double> w(length);
  const double step = 2 * std::numbers::pi / static_cast<double>(length - 1);
  for (std::size_t i = 0; i < length; ++i) {
    const double x = step * static_cast<double>(i);
    w[i] = type == SptkWindow::Blackman ? 0.42 - 0.5 * std::cos(x) + 0.08 * std::cos(x + x)
                                        : 0.54 - 0.46 * std::cos(x);
  }
  double gain = 1;
  if (normalisation == WindowNormalisation::Power) {
    gain = 0;
    for (double v : w) gain += v * v;
    gain = std::sqrt(gain);
  } else if (normalisation == WindowNormalisation::Magnitude) {
    gain = 0;
    for (double v : w) gain += v;
  }
  for (double& v : w) v /= gain;
  return w;
}

std::vector<std::vector<double>> sptk_frames(std::span<const double> samples, std::size_t length,
                                             std::size_t period) {
  if (length == 0 || period == 0)
    throw Error("sptk_frames",
                fmt::format("frame length {} and period {} must be >= 1", length, period));
  const std::size_t count = (samples.size() + period - 1) / period;
  std::vector<std::vector<double>> frames(count);
  for (std::size_t f = 0; f < count; ++f) sptk_frame(samples, f, length, period, frames[f]);
  return frames;
}

void sptk_frame(std::span<const double> samples, std::size_t index, std::size_t length,
                std::size_t period, std::vector<double>& out) {
  const auto start =
      static_cast<std::ptrdiff_t>(index * period) - static_cast<std::ptrdiff_t>(length / 2);
  const auto total = static_cast<std::ptrdiff_t>(samples.size());
  out.assign(length, 0.0);
  for (std::size_t i = 0; i < length; ++i) {
    const std::ptrdiff_t s = start + static_cast<std::ptrdiff_t>(i);
    if (s >= 0 && s < total) out[i] = samples[static_cast<std::size_t>(s)];
  }
}

double default_alpha(double sample_rate) {
  static constexpr std::array<std::pair<double, double>, 8> kTable = {{{8000, 0.31},
                                                                       {10000, 0.35},
                                                                       {12000, 0.37},
                                                                       {16000, 0.42},
                                                                       {22050, 0.45},
                                                                       {32000, 0.45},
                                                                       {44100, 0.53},
                                                                       {48000, 0.55}}};
  for (const auto& [rate, alpha] : kTable)
    if (sample_rate == rate) return alpha;
  throw Error("default_alpha",
              fmt::format("no standard all-pass constant for {} Hz (8000, 10000, 12000, 16000, "
                          "22050, 32000, 44100 or 48000)",
                          sample_rate));
}

}  // namespace lasyn
