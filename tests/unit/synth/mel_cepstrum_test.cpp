#include "synth/mel_cepstrum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;

// z~^-1 = (z^-1 - alpha) / (1 - alpha z^-1) at z = exp(i w): the definition of the mel axis.
cd warped_delay(double w, double alpha) {
  const cd delay = std::polar(1.0, -w);
  return (delay - alpha) / (1.0 - alpha * delay);
}

// log H(exp(i w)) = sum mc(m) z~^-m, straight from the definition (no frequency transform).
cd log_mel_spectrum(const std::vector<double>& mc, double alpha, double w) {
  const cd z = warped_delay(w, alpha);
  cd sum = 0, power = 1;
  for (double c : mc) {
    sum += c * power;
    power *= z;
  }
  return sum;
}

// The minimum-phase impulse response whose N-point DFT is exactly exp(log H) on the DFT grid,
// by a naive inverse DFT, so its periodogram is |H|^2 at every bin.
std::vector<double> impulse_response(const std::vector<double>& mc, double alpha, int n) {
  std::vector<cd> spectrum(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) spectrum[k] = std::exp(log_mel_spectrum(mc, alpha, 2 * kPi * k / n));
  std::vector<double> h(static_cast<std::size_t>(n));
  for (int t = 0; t < n; ++t) {
    cd sum = 0;
    for (int k = 0; k < n; ++k) sum += spectrum[k] * std::polar(1.0, 2 * kPi * k * t / n);
    EXPECT_NEAR(sum.imag() / n, 0, 1e-12);
    h[t] = sum.real() / n;
  }
  return h;
}

// The mel-cepstrum of a filter given by its log spectrum, by integrating over the warped
// axis: mc(m) = (1 / 2 pi) integral of log H(w(v)) exp(i m v) dv, w(v) the linear frequency
// where the warped one is v.
std::vector<double> mel_cepstrum_by_integration(cd (*log_h)(cd), double alpha, int order) {
  constexpr int kPoints = 8192;
  std::vector<double> mc(static_cast<std::size_t>(order + 1), 0.0);
  for (int k = 0; k < kPoints; ++k) {
    const double v = 2 * kPi * k / kPoints;
    const cd warped = std::polar(1.0, -v);
    const cd delay = (warped + alpha) / (1.0 + alpha * warped);  // z^-1 at that point
    const cd value = log_h(delay);
    for (int m = 0; m <= order; ++m) mc[m] += (value * std::polar(1.0, m * v)).real() / kPoints;
  }
  return mc;
}

// The UELS criterion mcep minimises, mean over bins of P / |H|^2 - ln(P / |H|^2) - 1.
double uels(const std::vector<double>& frame, const std::vector<double>& mc, double alpha, int n) {
  double sum = 0;
  for (int k = 0; k < n; ++k) {
    cd x = 0;
    for (std::size_t t = 0; t < frame.size(); ++t)
      x += frame[t] * std::polar(1.0, -2 * kPi * k * static_cast<double>(t) / n);
    const double ratio =
        std::norm(x) / std::exp(2 * log_mel_spectrum(mc, alpha, 2 * kPi * k / n).real());
    sum += ratio - std::log(ratio) - 1;
  }
  return sum / n;
}

MelCepstrumOptions tight(int order, double alpha, int fft_length) {
  MelCepstrumOptions o;
  o.order = order;
  o.alpha = alpha;
  o.fft_length = fft_length;
  o.threshold = 1e-13;
  o.max_iterations = 100;
  o.small_value = 0;
  return o;
}

TEST(MelCepstrum, RecoversTheMelCepstrumOfItsOwnModelSpectrum) {
  const std::vector<double> truth = {0.8, 0.9, -0.4, 0.25, -0.1};
  for (double alpha : {0.0, 0.42, 0.55}) {
    const std::vector<double> frame = impulse_response(truth, alpha, 512);
    const MelCepstrumResult r = MelCepstrumAnalyzer(tight(34, alpha, 512)).analyse(frame);
    ASSERT_EQ(r.coefficients.size(), 35u);
    EXPECT_TRUE(r.converged);
    for (std::size_t m = 0; m < 35; ++m)
      EXPECT_NEAR(r.coefficients[m], m < truth.size() ? truth[m] : 0.0, 1e-9)
          << "alpha " << alpha << " m " << m;
  }
}

cd log_one_plus_half_delay(cd delay) { return std::log(1.0 + 0.5 * delay); }

// An FIR frame {1, 0.5}: its cepstrum is ln(1 + 0.5 z^-1) = sum (-1)^(n+1) 0.5^n / n z^-n, and
// on the mel axis mc(0) = ln(1 + 0.5 alpha), mc(1) = 0.5 (1 - alpha^2) / (1 + 0.5 alpha).
TEST(MelCepstrum, FirFrameMatchesItsAnalyticMelCepstrum) {
  const std::vector<double> frame = {1.0, 0.5};
  const std::vector<double> plain = mel_cepstrum(frame, tight(20, 0.0, 512));
  EXPECT_NEAR(plain[0], 0.0, 1e-7);
  EXPECT_NEAR(plain[1], 0.5, 1e-7);
  EXPECT_NEAR(plain[2], -0.125, 1e-7);
  EXPECT_NEAR(plain[3], 1.0 / 24, 1e-7);
  EXPECT_NEAR(plain[4], -1.0 / 64, 1e-7);

  const std::vector<double> mel = mel_cepstrum(frame, tight(34, 0.42, 512));
  EXPECT_NEAR(mel[0], std::log(1.21), 1e-5);
  EXPECT_NEAR(mel[1], 0.5 * (1 - 0.42 * 0.42) / 1.21, 1e-5);
  const std::vector<double> expected =
      mel_cepstrum_by_integration(log_one_plus_half_delay, 0.42, 34);
  // The model stops at order 34 while the truth decays as 0.76^m / m, 2e-6 at m = 35.
  for (std::size_t m = 0; m < 35; ++m) EXPECT_NEAR(mel[m], expected[m], 2e-5) << "m " << m;
}

// Order 0 fits the gain alone: exp(2 mc(0)) = mean periodogram = sum x^2 (Parseval).
TEST(MelCepstrum, OrderZeroIsHalfTheLogPower) {
  const std::vector<double> frame = {1.0, 0.5};
  const std::vector<double> mc = mel_cepstrum(frame, tight(0, 0.42, 4));
  ASSERT_EQ(mc.size(), 1u);
  EXPECT_NEAR(mc[0], 0.5 * std::log(1.25), 1e-10);
}

// A frame that is no model spectrum: the result is a minimum of the UELS criterion, each
// coefficient nudged either way raises it; mcep's own stopping rule lands close to it.
TEST(MelCepstrum, MinimisesTheUelsCriterionOnANoisyVowel) {
  Rng rng(7);
  const std::vector<double> window = sptk_window(400, SptkWindow::Hamming);
  std::vector<double> frame(400);
  for (std::size_t t = 0; t < frame.size(); ++t) {
    const double s = static_cast<double>(t) / 16000;
    double v = 0.05 * rng.normal();
    for (int h = 1; h <= 30; ++h)
      v += std::sin(2 * kPi * 180 * h * s) / (1 + std::pow((180.0 * h - 700) / 150, 2)) / h;
    frame[t] = v * window[t];
  }
  const int order = 12;
  const MelCepstrumResult best = MelCepstrumAnalyzer(tight(order, 0.42, 512)).analyse(frame);
  ASSERT_TRUE(best.converged);
  const double at_best = uels(frame, best.coefficients, 0.42, 512);
  for (int m = 0; m <= order; ++m) {
    for (double delta : {-1e-3, 1e-3}) {
      std::vector<double> nudged = best.coefficients;
      nudged[m] += delta;
      EXPECT_GT(uels(frame, nudged, 0.42, 512), at_best) << "m " << m << " delta " << delta;
    }
  }
  MelCepstrumOptions usual;
  usual.order = order;
  const MelCepstrumResult r = MelCepstrumAnalyzer(usual).analyse(frame);
  EXPECT_GE(r.iterations, 1);
  EXPECT_LT(r.iterations, best.iterations);
  for (int m = 0; m <= order; ++m) EXPECT_NEAR(r.coefficients[m], best.coefficients[m], 2e-2);
}

TEST(MelCepstrum, SilenceIsFlooredBySmallValue) {
  const std::vector<double> zeros(400, 0.0);
  const std::vector<double> mc = mel_cepstrum(zeros);  // small value 1e-8, the HTS recipe's
  ASSERT_EQ(mc.size(), 35u);
  EXPECT_NEAR(mc[0], 0.5 * std::log(1e-8), 1e-12);
  for (std::size_t m = 1; m < mc.size(); ++m) EXPECT_NEAR(mc[m], 0.0, 1e-12);
  MelCepstrumOptions no_floor;
  no_floor.small_value = 0;
  EXPECT_THROW(mel_cepstrum(zeros, no_floor), Error);
}

TEST(MelCepstrum, ChoosesTheFftLengthFromTheFrame) {
  Rng rng(3);
  std::vector<double> frame(400);
  for (double& v : frame) v = rng.normal();
  MelCepstrumOptions fixed;
  fixed.fft_length = 512;
  EXPECT_EQ(mel_cepstrum(frame), mel_cepstrum(frame, fixed));
  fixed.fft_length = 256;
  EXPECT_THROW(mel_cepstrum(frame, fixed), Error);
}

TEST(MelCepstrum, RejectsBadOptionsAndFrames) {
  const auto with = [](auto change) {
    MelCepstrumOptions o;
    change(o);
    return o;
  };
  EXPECT_THROW(MelCepstrumAnalyzer(with([](auto& o) { o.order = -1; })), Error);
  EXPECT_THROW(MelCepstrumAnalyzer(with([](auto& o) { o.alpha = 1; })), Error);
  EXPECT_THROW(MelCepstrumAnalyzer(with([](auto& o) { o.alpha = NAN; })), Error);
  EXPECT_THROW(MelCepstrumAnalyzer(with([](auto& o) { o.fft_length = 500; })), Error);
  EXPECT_THROW(MelCepstrumAnalyzer(with([](auto& o) { o.fft_length = 64; })), Error);  // 34 >= 32
  EXPECT_THROW(MelCepstrumAnalyzer(with([](auto& o) { o.max_iterations = -1; })), Error);
  EXPECT_THROW(MelCepstrumAnalyzer(with([](auto& o) { o.threshold = -1; })), Error);
  EXPECT_THROW(MelCepstrumAnalyzer(with([](auto& o) { o.small_value = INFINITY; })), Error);
  EXPECT_THROW(MelCepstrumAnalyzer(with([](auto& o) { o.small_value = -1e-8; })), Error);
  MelCepstrumAnalyzer analyzer({});
  EXPECT_THROW(analyzer.analyse({}), Error);
  const std::vector<double> bad = {1.0, NAN, 0.5};
  EXPECT_THROW(analyzer.analyse(bad), Error);
  const std::vector<double> huge(8, 1e300);  // periodogram overflows
  EXPECT_THROW(analyzer.analyse(huge), Error);
  try {
    analyzer.analyse(bad);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sample 1"), std::string::npos) << e.what();
  }
}

// Values printed by SPTK 3.9: `echo 1 1 1 1 1 1 1 1 | x2x +af | window -l 8 [-w 1] [-n 2]`.
TEST(SptkWindow, MatchesSptkWindowTool) {
  const std::vector<double> blackman = sptk_window(8);
  const double b[] = {0, 0.0619457, 0.314465, 0.630297};
  const std::vector<double> hamming = sptk_window(8, SptkWindow::Hamming);
  const double h[] = {0.0479102, 0.151633, 0.384695, 0.571596};
  const std::vector<double> by_sum =
      sptk_window(8, SptkWindow::Hamming, WindowNormalisation::Magnitude);
  const double s[] = {0.0207254, 0.0655945, 0.166414, 0.247266};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(blackman[i], b[i], 1e-6);
    EXPECT_NEAR(blackman[7 - i], b[i], 1e-6);
    EXPECT_NEAR(hamming[i], h[i], 1e-6);
    EXPECT_NEAR(by_sum[7 - i], s[i], 1e-6);
  }
  const std::vector<double> raw = sptk_window(5, SptkWindow::Blackman, WindowNormalisation::None);
  EXPECT_NEAR(raw[1], 0.42 - 0.08, 1e-15);  // cos(pi/2) = 0, cos(pi) = -1
  EXPECT_NEAR(raw[2], 1.0, 1e-15);
  EXPECT_THROW(sptk_window(1), Error);
}

// `ramp -s 1 -l N | frame -l 8 -p 3` (SPTK 3.9) gave these rows; frames = ceil(N / 3).
TEST(SptkFrames, MatchesSptkFrameTool) {
  std::vector<double> ramp(23);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<double>(i + 1);
  const auto frames = sptk_frames(ramp, 8, 3);
  ASSERT_EQ(frames.size(), 8u);
  EXPECT_EQ(frames[0], (std::vector<double>{0, 0, 0, 0, 1, 2, 3, 4}));
  EXPECT_EQ(frames[1], (std::vector<double>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(frames[7], (std::vector<double>{18, 19, 20, 21, 22, 23, 0, 0}));
  const std::vector<double> ten(ramp.begin(), ramp.begin() + 10);
  const auto odd = sptk_frames(ten, 7, 3);
  ASSERT_EQ(odd.size(), 4u);
  EXPECT_EQ(odd[0], (std::vector<double>{0, 0, 0, 1, 2, 3, 4}));
  EXPECT_EQ(odd[3], (std::vector<double>{7, 8, 9, 10, 0, 0, 0}));
  for (std::size_t n : {1, 3, 4, 6, 7}) {
    const std::vector<double> part(ramp.begin(), ramp.begin() + static_cast<long>(n));
    EXPECT_EQ(sptk_frames(part, 8, 3).size(), (n + 2) / 3) << n;
  }
  EXPECT_TRUE(sptk_frames({}, 8, 3).empty());
  EXPECT_THROW(sptk_frames(ramp, 0, 3), Error);
  EXPECT_THROW(sptk_frames(ramp, 8, 0), Error);
}

TEST(DefaultAlpha, FollowsTheHtsTable) {
  EXPECT_EQ(default_alpha(8000), 0.31);
  EXPECT_EQ(default_alpha(16000), 0.42);
  EXPECT_EQ(default_alpha(22050), 0.45);
  EXPECT_EQ(default_alpha(32000), 0.45);
  EXPECT_EQ(default_alpha(44100), 0.53);
  EXPECT_EQ(default_alpha(48000), 0.55);
  EXPECT_THROW(default_alpha(11025), Error);
}

}  // namespace
}  // namespace lasyn
