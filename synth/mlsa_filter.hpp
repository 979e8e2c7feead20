#pragma once

// The MLSA (mel log spectrum approximation) filter of Imai, as SPTK 3.9's `mlsadf` and
// hts_engine API 1.10 (HTS_Vocoder.c) run it. A mel-cepstrum c(0..M) at all-pass constant
// alpha describes
//     H(z) = exp(sum_m c(m) zt^-m),   zt^-1 = (z^-1 - alpha) / (1 - alpha z^-1).
// mel_cepstrum_to_mlsa rewrites the exponent as b(0) + sum_{m>=1} b(m) Phi_m(z) with
//     Phi_m(z) = (1 - alpha^2) z^-1 / (1 - alpha z^-1) * zt^-(m-1),
// which has no delay-free path, so exp(F) can be realised with feedback. The filter is the gain
// exp(b(0)) and a cascade exp(F1) exp(F2), F1 = b(1) Phi_1 and F2 = sum_{m>=2} b(m) Phi_m,
// each exp approximated by the modified Padé form
//     exp(F) ~ (sum_l A_l F^l) / (sum_l A_l (-F)^l),   l = 0..L, L = 4 or 5,
// with SPTK's coefficients A_l (chosen for a small log error over a wide range of |F|, not the
// textbook Padé ones). Splitting off F1 keeps |F| of each stage within that range for speech.
//
// The inverse filter (`mlsadf -v`) is the same filter with every b negated: the Padé form R
// satisfies R(-F) = 1 / R(F), so with constant coefficients it undoes the forward filter
// exactly (up to rounding); with coefficients that change over time it does so approximately.

#include <span>
#include <vector>

namespace lasyn {

// SPTK `mc2b`: b(M) = c(M), b(m) = c(m) - alpha b(m + 1). Throws Error if mc is empty, or any
// value or alpha is not finite, or |alpha| >= 1.
std::vector<double> mel_cepstrum_to_mlsa(std::span<const double> mc, double alpha);

// One MLSA filter with its state, fed one sample at a time with the coefficients b for that
// sample (they may change from sample to sample, as when interpolating between frames).
class MlsaFilter {
 public:
  // order M >= 0 (b has M + 1 values), |alpha| < 1, pade_order 4 or 5; otherwise Error.
  MlsaFilter(int order, double alpha, int pade_order = 5);

  // exp(b(0)) x filtered (`mlsadf`): b must have order + 1 values. Throws Error if the output
  // is not finite (an unstable filter: coefficients outside the Padé form's range, or not
  // finite themselves).
  double filter(double x, std::span<const double> b);
  // x filtered without the gain exp(b(0)) (`mlsadf -k`); b(0) is ignored.
  double filter_without_gain(double x, std::span<const double> b);
  // Back to the all-zero state of a new filter.
  void reset();

  int order() const { return order_; }
  double alpha() const { return alpha_; }
  int pade_order() const { return pade_order_; }

 private:
  // One exp(F) section: held_[l] is the input of the l-th basic filter F at the previous sample
  // (l = 0 is the section's own feedback-summed input).
  struct Section {
    std::vector<double> held;
  };
  double first_section(double x, double b1);
  double second_section(double x, std::span<const double> b);
  // The basic filter b(2..M) applied to the chain state `chain` fed with `input_before` (the
  // chain input at the previous sample).
  double second_basic(double input_before, std::span<const double> b, std::span<double> chain);

  int order_;
  double alpha_;
  int pade_order_;
  std::span<const double> pade_;  // A_1..A_L
  Section first_, second_;
  std::vector<double> first_poles_;  // per Padé term: the state of Phi_1
  std::vector<double> chains_;       // per Padé term: M values, the state of Phi_1..Phi_M
};

struct MlsaSynthesisOptions {
  int frame_period = 80;  // samples per frame (`-p`)
  // Coefficients are updated every this many samples (`-i`), 1 <= interpolation_period <=
  // frame_period.
  int interpolation_period = 1;
  int pade_order = 5;     // `-P`
  bool with_gain = true;  // false: `-k`
};

// What `mlsadf -m M -a alpha -p P -i I -P L [-k]` writes for these mel-cepstra (one vector of
// M + 1 values per frame, all of the same size) and this excitation: frame t covers samples
// t P .. t P + P - 1, where the coefficients b (of mc2b) move linearly from frame t's to frame
// t + 1's, updated first after (I + 1) / 2 samples and then every I samples. As in `mlsadf`,
// the last frame only ends the interpolation, so the output has min(excitation size,
// (frames - 1) P) samples. Throws Error on frames of differing sizes, non-finite values or bad
// options, and if the filter turns unstable.
std::vector<double> mlsa_synthesis(std::span<const double> excitation,
                                   const std::vector<std::vector<double>>& mel_cepstra,
                                   double alpha, const MlsaSynthesisOptions& options = {});

// `mlsadf -v`: the inverse filter, which turns speech into the residual (the excitation that
// mlsa_synthesis would need to produce it), under the same conventions as mlsa_synthesis.
std::vector<double> mlsa_inverse_filtering(std::span<const double> speech,
                                           const std::vector<std::vector<double>>& mel_cepstra,
                                           double alpha, const MlsaSynthesisOptions& options = {});

}  // namespace lasyn
