#include "synth/mlsa_filter.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "core/error.hpp"

namespace lasyn {
namespace {

const char* const kWhere = "mlsa filter";
constexpr int kMaxPadeOrder = 5;

// A_1..A_L of SPTK's _mlsadf.c (A_0 = 1), the same as hts_engine's for L = 5: the published
// MLSA constants, fitted to keep the log-magnitude error within 0.24 dB (L = 4) or 0.2735 dB
// (L = 5) for |F| up to 4.5 or 6.0 (SPTK mlsacheck's bounds), rather than the Taylor-matching
// Padé ones (1/2, 3/28, ...).
constexpr std::array<double, 4> kPade4 = {0.4999273, 0.1067005, 0.01170221, 0.0005656279};
constexpr std::array<double, 5> kPade5 = {0.4999391, 0.1107098, 0.01369984, 0.0009564853,
                                          0.00003041721};

void check_alpha(double alpha, const std::string& where) {
  if (!std::isfinite(alpha) || std::abs(alpha) >= 1) {
    throw Error(where,
                fmt::format("all-pass constant alpha must satisfy |alpha| < 1, got {:f}", alpha));
  }
}

// Given the outputs y[1..L] of a section's L chained basic filters (computed from inputs held
// since the previous sample, so there is no delay-free loop), closes the Padé feedback:
// u = x + sum_l (-1)^(l+1) A_l y_l is the section's filter input, and its output is
// u + sum_l A_l y_l, i.e. D(F) / D(-F) x with D(w) = sum_l A_l w^l.
double close_section(double x, std::span<const double> pade, std::span<const double> y,
                     std::vector<double>& held) {
  double feedback = 0, forward = 0;
  for (std::size_t l = 1; l <= pade.size(); ++l) {
    const double term = pade[l - 1] * y[l];
    feedback += (l % 2 == 1) ? term : -term;
    forward += term;
  }
  const double u = x + feedback;
  held[0] = u;
  for (std::size_t l = 1; l < held.size(); ++l) held[l] = y[l];
  return u + forward;
}

void check_finite_frames(const std::vector<std::vector<double>>& frames, const std::string& where) {
  if (frames.empty()) throw Error(where, "no mel-cepstrum frames");
  const std::size_t size = frames[0].size();
  if (size == 0) throw Error(where, "frame 0: empty mel-cepstrum");
  for (std::size_t t = 0; t < frames.size(); ++t) {
    if (frames[t].size() != size) {
      throw Error(where, fmt::format("frame {}: expected {} coefficients (as frame 0), found {}", t,
                                     size, frames[t].size()));
    }
    for (std::size_t m = 0; m < size; ++m) {
      if (!std::isfinite(frames[t][m])) {
        throw Error(where, fmt::format("frame {}: coefficient {} is not finite", t, m));
      }
    }
  }
}

void check_options(const MlsaSynthesisOptions& options, const std::string& where) {
  if (options.frame_period < 1) {
    throw Error(where,
                fmt::format("frame period must be at least 1, got {}", options.frame_period));
  }
  if (options.interpolation_period < 1 || options.interpolation_period > options.frame_period) {
    throw Error(where, fmt::format("interpolation period must be in [1, frame period {}], got {}",
                                   options.frame_period, options.interpolation_period));
  }
}

void check_signal(std::span<const double> signal, const std::string& where) {
  for (std::size_t n = 0; n < signal.size(); ++n) {
    if (!std::isfinite(signal[n])) {
      throw Error(where, fmt::format("input sample {} is not finite", n));
    }
  }
}

// The shared body of synthesis and inverse filtering: `sign` -1 negates every b.
std::vector<double> run_frames(std::span<const double> input,
                               const std::vector<std::vector<double>>& mel_cepstra, double alpha,
                               const MlsaSynthesisOptions& options, double sign,
                               const std::string& where) {
  check_alpha(alpha, where);
  check_options(options, where);
  check_finite_frames(mel_cepstra, where);
  check_signal(input, where);
  std::vector<std::vector<double>> b;
  b.reserve(mel_cepstra.size());
  for (const auto& mc : mel_cepstra) {
    b.push_back(mel_cepstrum_to_mlsa(mc, alpha));
    for (double& v : b.back()) v *= sign;
  }
  const auto period = static_cast<std::size_t>(options.frame_period);
  const std::size_t total = std::min(input.size(), (b.size() - 1) * period);
  const int order = static_cast<int>(b[0].size()) - 1;
  MlsaFilter filter(order, alpha, options.pade_order);
  std::vector<double> output(total);
  std::vector<double> current(b[0].size()), step(b[0].size());
  const double fraction =
      static_cast<double>(options.interpolation_period) / static_cast<double>(options.frame_period);
  for (std::size_t t = 0; t + 1 < b.size() && t * period < total; ++t) {
    current = b[t];
    for (std::size_t m = 0; m < current.size(); ++m) step[m] = (b[t + 1][m] - b[t][m]) * fraction;
    // mlsadf centres its updates: the first one after half an interpolation period.
    int countdown = (options.interpolation_period + 1) / 2;
    for (std::size_t n = t * period; n < std::min(total, (t + 1) * period); ++n) {
      try {
        output[n] = options.with_gain ? filter.filter(input[n], current)
                                      : filter.filter_without_gain(input[n], current);
      } catch (const Error& e) {
        throw Error(where, fmt::format("sample {}: {}", n, e.what()));
      }
      if (--countdown == 0) {
        for (std::size_t m = 0; m < current.size(); ++m) current[m] += step[m];
        countdown = options.interpolation_period;
      }
    }
  }
  return output;
}

}  // namespace

std::vector<double> mel_cepstrum_to_mlsa(std::span<const double> mc, double alpha) {
  const std::string where = "mel_cepstrum_to_mlsa";
  check_alpha(alpha, where);
  if (mc.empty()) throw Error(where, "empty mel-cepstrum");
  std::vector<double> b(mc.size());
  for (std::size_t i = mc.size(); i-- > 0;) {
    if (!std::isfinite(mc[i])) {
      throw Error(where, fmt::format("coefficient {} is not finite", i));
    }
    b[i] = mc[i] - (i + 1 < mc.size() ? alpha * b[i + 1] : 0.0);
  }
  return b;
}

MlsaFilter::MlsaFilter(int order, double alpha, int pade_order)
    : order_(order), alpha_(alpha), pade_order_(pade_order) {
  if (order < 0) throw Error(kWhere, fmt::format("order must be at least 0, got {}", order));
  check_alpha(alpha, kWhere);
  if (pade_order == 4) {
    pade_ = kPade4;
  } else if (pade_order == 5) {
    pade_ = kPade5;
  } else {
    throw Error(kWhere, fmt::format("Pade order must be 4 or 5, got {}", pade_order));
  }
  const auto terms = static_cast<std::size_t>(pade_order);
  first_.held.assign(terms, 0.0);
  second_.held.assign(terms, 0.0);
  first_poles_.assign(terms, 0.0);
  chains_.assign(terms * static_cast<std::size_t>(order), 0.0);
}

void MlsaFilter::reset() {
  std::fill(first_.held.begin(), first_.held.end(), 0.0);
  std::fill(second_.held.begin(), second_.held.end(), 0.0);
  std::fill(first_poles_.begin(), first_poles_.end(), 0.0);
  std::fill(chains_.begin(), chains_.end(), 0.0);
}

double MlsaFilter::filter(double x, std::span<const double> b) {
  if (b.empty()) throw Error(kWhere, "no coefficients");
  return filter_without_gain(x * std::exp(b[0]), b);
}

double MlsaFilter::filter_without_gain(double x, std::span<const double> b) {
  if (b.size() != static_cast<std::size_t>(order_) + 1) {
    throw Error(kWhere, fmt::format("expected {} coefficients, got {}", order_ + 1, b.size()));
  }
  double y = x;
  if (order_ >= 1) y = first_section(y, b[1]);
  if (order_ >= 2) y = second_section(y, b);
  if (!std::isfinite(y)) {
    throw Error(kWhere, "output is not finite (unstable filter: coefficients too large)");
  }
  return y;
}

// F1 = b(1) Phi_1: each of the L terms is a one-pole low-pass (1 - alpha^2) z^-1 /
// (1 - alpha z^-1) of the previous term's held input, scaled by b(1).
double MlsaFilter::first_section(double x, double b1) {
  std::array<double, kMaxPadeOrder + 1> y{};
  const double gain = 1 - alpha_ * alpha_;
  for (std::size_t l = 1; l <= pade_.size(); ++l) {
    double& pole = first_poles_[l - 1];
    pole = alpha_ * pole + gain * first_.held[l - 1];
    y[l] = b1 * pole;
  }
  return close_section(x, pade_, std::span<const double>(y.data(), pade_.size() + 1), first_.held);
}

double MlsaFilter::second_section(double x, std::span<const double> b) {
  std::array<double, kMaxPadeOrder + 1> y{};
  const auto length = static_cast<std::size_t>(order_);
  for (std::size_t l = 1; l <= pade_.size(); ++l) {
    y[l] = second_basic(second_.held[l - 1], b,
                        std::span<double>(chains_.data() + (l - 1) * length, length));
  }
  return close_section(x, pade_, std::span<const double>(y.data(), pade_.size() + 1), second_.held);
}

// chain[k] is the output of Phi_(k+1) at this sample: a one-pole low-pass with a delay, then k
// all-pass sections zt^-1. Each all-pass update needs its input's value one sample back, which
// is what chain[k - 1] held before it was updated.
double MlsaFilter::second_basic(double input_before, std::span<const double> b,
                                std::span<double> chain) {
  double lower_before = chain[0];
  chain[0] = alpha_ * chain[0] + (1 - alpha_ * alpha_) * input_before;
  double y = 0;
  for (std::size_t k = 1; k < chain.size(); ++k) {
    const double before = chain[k];
    chain[k] = lower_before + alpha_ * (before - chain[k - 1]);
    lower_before = before;
    y += b[k + 1] * chain[k];
  }
  return y;
}

std::vector<double> mlsa_synthesis(std::span<const double> excitation,
                                   const std::vector<std::vector<double>>& mel_cepstra,
                                   double alpha, const MlsaSynthesisOptions& options) {
  return run_frames(excitation, mel_cepstra, alpha, options, 1.0, "mlsa_synthesis");
}

std::vector<double> mlsa_inverse_filtering(std::span<const double> speech,
                                           const std::vector<std::vector<double>>& mel_cepstra,
                                           double alpha, const MlsaSynthesisOptions& options) {
  return run_frames(speech, mel_cepstra, alpha, options, -1.0, "mlsa_inverse_filtering");
}

}  // namespace lasyn
