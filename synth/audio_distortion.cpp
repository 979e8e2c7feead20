#include "synth/audio_distortion.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.hpp"

namespace lasyn {
namespace {

constexpr const char* kWhere = "audio distortion";

double mean_or_nan(double sum, std::size_t count) {
  return count == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(count);
}

void check_mask(const std::vector<bool>& mask, std::size_t frames) {
  if (mask.size() != frames)
    throw Error(kWhere, fmt::format("mask has {} entries for {} frames", mask.size(), frames));
}

void check_mel_cepstra(const Eigen::MatrixXd& original, const Eigen::MatrixXd& synthesized) {
  if (original.rows() != synthesized.rows() || original.cols() != synthesized.cols()) {
    throw Error(kWhere,
                fmt::format("mel-cepstra of {}x{} and {}x{} differ in shape", original.rows(),
                            original.cols(), synthesized.rows(), synthesized.cols()));
  }
  if (original.cols() < 2)
    throw Error(kWhere, fmt::format("mel-cepstra of {} columns have no c(1)", original.cols()));
  if (!original.allFinite()) throw Error(kWhere, "original mel-cepstrum has a non-finite value");
  if (!synthesized.allFinite())
    throw Error(kWhere, "synthesized mel-cepstrum has a non-finite value");
}

void check_f0(std::span<const double> f0, const char* which) {
  for (std::size_t t = 0; t < f0.size(); ++t) {
    if (!std::isfinite(f0[t]) || f0[t] < 0)
      throw Error(kWhere,
                  fmt::format("{} F0 of frame {} is {}, not a finite value >= 0", which, t, f0[t]));
  }
}

void check_f0_pair(std::span<const double> original, std::span<const double> synthesized) {
  if (original.size() != synthesized.size()) {
    throw Error(kWhere, fmt::format("F0 tracks of {} and {} frames differ in length",
                                    original.size(), synthesized.size()));
  }
  check_f0(original, "original");
  check_f0(synthesized, "synthesized");
}

// The conventional constants (Kubichek 1993); the 2 counts the mirror terms c(-m) of the
// two-sided cepstrum. By Parseval, this is half the RMS difference, over the warped frequency
// axis, of the two log amplitude spectra in dB with their gains c(0) equalised.
double frame_mcd_db(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, Eigen::Index t) {
  const auto difference = a.row(t).tail(a.cols() - 1) - b.row(t).tail(b.cols() - 1);
  return 10 / std::numbers::ln10 * std::sqrt(2 * difference.squaredNorm());
}

}  // namespace

void AudioDistortion::add_mel_cepstra(const Eigen::MatrixXd& original,
                                      const Eigen::MatrixXd& synthesized,
                                      const std::vector<bool>& mask) {
  check_mel_cepstra(original, synthesized);
  check_mask(mask, static_cast<std::size_t>(original.rows()));
  for (Eigen::Index t = 0; t < original.rows(); ++t) {
    if (!mask[static_cast<std::size_t>(t)]) continue;
    mcd_sum += frame_mcd_db(original, synthesized, t);
    ++mcd_frames;
  }
}

void AudioDistortion::add_mel_cepstra(const Eigen::MatrixXd& original,
                                      const Eigen::MatrixXd& synthesized) {
  add_mel_cepstra(original, synthesized,
                  std::vector<bool>(static_cast<std::size_t>(original.rows()), true));
}

void AudioDistortion::add_f0(std::span<const double> original, std::span<const double> synthesized,
                             const std::vector<bool>& mask) {
  check_f0_pair(original, synthesized);
  check_mask(mask, original.size());
  for (std::size_t t = 0; t < original.size(); ++t) {
    if (!mask[t]) continue;
    const bool voiced = original[t] > 0, synthesized_voiced = synthesized[t] > 0;
    ++voicing_frames;
    if (voiced && !synthesized_voiced) ++voiced_to_unvoiced;
    if (!voiced && synthesized_voiced) ++unvoiced_to_voiced;
    if (voiced && synthesized_voiced) {
      const double cents = 1200 * std::log2(original[t] / synthesized[t]);
      f0_squared_cents_sum += cents * cents;
      ++f0_frames;
    }
  }
}

void AudioDistortion::add_f0(std::span<const double> original,
                             std::span<const double> synthesized) {
  add_f0(original, synthesized, std::vector<bool>(original.size(), true));
}

AudioDistortion& AudioDistortion::operator+=(const AudioDistortion& other) {
  mcd_sum += other.mcd_sum;
  mcd_frames += other.mcd_frames;
  f0_squared_cents_sum += other.f0_squared_cents_sum;
  f0_frames += other.f0_frames;
  voicing_frames += other.voicing_frames;
  voiced_to_unvoiced += other.voiced_to_unvoiced;
  unvoiced_to_voiced += other.unvoiced_to_voiced;
  return *this;
}

double AudioDistortion::mcd_db() const { return mean_or_nan(mcd_sum, mcd_frames); }

double AudioDistortion::f0_rmse_cents() const {
  return std::sqrt(mean_or_nan(f0_squared_cents_sum, f0_frames));
}

double AudioDistortion::voicing_error() const {
  return mean_or_nan(static_cast<double>(voiced_to_unvoiced + unvoiced_to_voiced), voicing_frames);
}

std::vector<bool> voiced_in_both(std::span<const double> original,
                                 std::span<const double> synthesized) {
  check_f0_pair(original, synthesized);
  std::vector<bool> mask(original.size());
  for (std::size_t t = 0; t < original.size(); ++t) mask[t] = original[t] > 0 && synthesized[t] > 0;
  return mask;
}

}  // namespace lasyn
