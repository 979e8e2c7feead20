// The MLSA filter against analytic references: mc2b by hand; a pure gain; at alpha 0 the
// impulse response of exp(sum c_m z^-m), whose power series follows from n h(n) =
// sum_k k c_k h(n - k); at alpha != 0 the frequency response exp(sum c_m zt^-m) on the unit
// circle; the output power of white noise through exp(c z^-1), I0(2c); frame interpolation
// by hand; the inverse filter; bad inputs.
#include "synth/mlsa_filter.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

std::vector<double> impulse_response(const std::vector<double>& mc, double alpha, int length,
                                     int pade = 5) {
  const std::vector<double> b = mel_cepstrum_to_mlsa(mc, alpha);
  MlsaFilter filter(static_cast<int>(mc.size()) - 1, alpha, pade);
  std::vector<double> h(length);
  for (int n = 0; n < length; ++n) h[n] = filter.filter(n == 0 ? 1.0 : 0.0, b);
  return h;
}

// exp(C(z)) for C(z) = sum_m c_m z^-m as a power series in z^-1 (c_0 included as the gain).
std::vector<double> exp_cepstrum_series(const std::vector<double>& c, int length) {
  std::vector<double> h(length, 0.0);
  h[0] = std::exp(c[0]);
  for (int n = 1; n < length; ++n) {
    for (int k = 1; k <= n && k < static_cast<int>(c.size()); ++k) h[n] += k * c[k] * h[n - k];
    h[n] /= n;
  }
  return h;
}

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

std::vector<double> white_noise(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<double> x(n);
  for (double& v : x) v = rng.normal();
  return x;
}

TEST(MelCepstrumToMlsa, HandComputed) {
  // b2 = 0.25, b1 = 0.5 - 0.4 * 0.25, b0 = 1 - 0.4 * 0.4.
  const std::vector<double> mc = {1.0, 0.5, 0.25};
  EXPECT_THAT(mel_cepstrum_to_mlsa(mc, 0.4),
              ::testing::Pointwise(::testing::DoubleNear(1e-15), {0.84, 0.4, 0.25}));
  EXPECT_THAT(mel_cepstrum_to_mlsa(mc, 0.0),
              ::testing::Pointwise(::testing::DoubleNear(0), {1.0, 0.5, 0.25}));
}

TEST(MlsaFilter, OnlyC0IsAPureGain) {
  std::vector<double> mc(25, 0.0);
  mc[0] = 0.7;
  const std::vector<double> b = mel_cepstrum_to_mlsa(mc, 0.42);
  EXPECT_DOUBLE_EQ(b[0], 0.7);
  for (int pade : {4, 5}) {
    MlsaFilter filter(24, 0.42, pade);
    const std::vector<double> x = white_noise(500, 1);
    for (double v : x) ASSERT_NEAR(filter.filter(v, b), std::exp(0.7) * v, 1e-12);
    MlsaFilter plain(24, 0.42, pade);
    for (double v : x) ASSERT_NEAR(plain.filter_without_gain(v, b), v, 1e-12);
  }
}

// exp(0.5 z^-1): h(n) = 0.5^n / n!. The first section alone (b(1) only) is exercised.
TEST(MlsaFilter, OneCoefficientAtAlphaZeroIsExpSeries) {
  const double c = 0.5;
  const std::vector<double> h = impulse_response({0.0, c}, 0.0, 20);
  double factorial = 1;
  for (int n = 0; n < 20; ++n) {
    if (n > 0) factorial *= n;
    EXPECT_NEAR(h[n], std::pow(c, n) / factorial, 1e-4) << n;
  }
  // SPTK's Padé coefficients are not Taylor-matching: D(w) / D(-w) = 1 + 2 A1 w + 2 A1^2 w^2
  // + O(w^3), so with A1 = 0.4999391 (order 5) h(1) and h(2) fall just short of 1/2 and 1/8.
  const double a1 = 0.4999391;
  EXPECT_NEAR(h[0], 1.0, 1e-15);
  EXPECT_NEAR(h[1], 2 * a1 * c, 1e-15);
  EXPECT_NEAR(h[2], 2 * a1 * a1 * c * c, 1e-15);
}

// At alpha 0 Phi_m = z^-m, so the filter must realise exp(sum c_m z^-m) for a full random
// cepstrum, which tests the second section (b(2..M)) and the cascade.
TEST(MlsaFilter, FullCepstrumAtAlphaZeroIsExpSeries) {
  Rng rng(11);
  std::vector<double> c(25);
  c[0] = 0.3;
  for (std::size_t m = 1; m < c.size(); ++m) c[m] = rng.normal(0.0, 0.5 / m);
  for (int pade : {4, 5}) {
    const std::vector<double> h = impulse_response(c, 0.0, 200, pade);
    const std::vector<double> reference = exp_cepstrum_series(c, 200);
    // Measured: 5.0e-5 (order 5) and 6.0e-5 (order 4), the Padé forms' own error.
    EXPECT_LT(max_abs_difference(h, reference), 1e-4) << pade;
    double energy = 0;
    for (double v : reference) energy += v * v;
    double error = 0;
    for (int n = 0; n < 200; ++n) error += (h[n] - reference[n]) * (h[n] - reference[n]);
    EXPECT_LT(std::sqrt(error / energy), 1e-4) << pade;
  }
}

// With alpha != 0 the response on the unit circle is exp(sum c_m zt^-m), zt^-1 the all-pass
// (e^-jw - alpha) / (1 - alpha e^-jw): this checks mc2b and the warped basic filters together.
TEST(MlsaFilter, FrequencyResponseIsExpOfWarpedCepstrum) {
  Rng rng(5);
  for (double alpha : {0.42, 0.55}) {
    std::vector<double> mc(35);
    mc[0] = -0.4;
    mc[1] = 1.2;
    for (std::size_t m = 2; m < mc.size(); ++m) mc[m] = rng.normal(0.0, 0.4 / m);
    const std::vector<double> h = impulse_response(mc, alpha, 4096);
    double worst_db = 0;
    for (int k = 0; k <= 64; ++k) {
      const double w = std::numbers::pi * k / 64;
      const std::complex<double> z1 = std::polar(1.0, -w);
      const std::complex<double> zt1 = (z1 - alpha) / (1.0 - alpha * z1);
      std::complex<double> exponent = 0, power = 1, response = 0, zn = 1;
      for (double c : mc) {
        exponent += c * power;
        power *= zt1;
      }
      for (double v : h) {
        response += v * zn;
        zn *= z1;
      }
      const std::complex<double> expected = std::exp(exponent);
      worst_db = std::max(worst_db, std::abs(20 * std::log10(std::abs(response / expected))));
      EXPECT_NEAR(std::arg(response / expected), 0.0, 5e-4) << alpha << " " << k;
    }
    // Measured: 0.0016 dB (alpha 0.42) and 0.0023 dB (0.55), phase within 1.7e-4 rad.
    EXPECT_LT(worst_db, 0.005) << alpha;
  }
}

// White noise through exp(c z^-1) has output power sum h(n)^2 = sum c^2n / n!^2 = I0(2c).
TEST(MlsaFilter, StableOnALongSignal) {
  const double c = 0.8;
  const std::vector<double> b = mel_cepstrum_to_mlsa(std::vector<double>{0.0, c}, 0.0);
  MlsaFilter filter(1, 0.0);
  const std::vector<double> x = white_noise(1'000'000, 2);
  double power = 0;
  for (double v : x) {
    const double y = filter.filter(v, b);
    power += y * y;
  }
  power /= static_cast<double>(x.size());
  EXPECT_NEAR(power, std::cyl_bessel_i(0.0, 2 * c), 0.01 * std::cyl_bessel_i(0.0, 2 * c));
  // After a million samples the state still dies away once the input stops.
  double tail = 0;
  for (int n = 0; n < 1000; ++n) tail = filter.filter(0.0, b);
  EXPECT_LT(std::abs(tail), 1e-12);
}

TEST(MlsaFilter, LongTimeVaryingSynthesisStaysBounded) {
  Rng rng(9);
  const int frames = 6000;  // 30 s at 80 samples a frame
  std::vector<std::vector<double>> mc(frames, std::vector<double>(25));
  for (int t = 0; t < frames; ++t) {
    mc[t][0] = std::sin(t / 37.0);
    mc[t][1] = 1.0 + 0.5 * std::sin(t / 23.0);
    for (int m = 2; m < 25; ++m) mc[t][m] = 0.3 / m * std::sin(t / (10.0 + m) + m);
  }
  const std::vector<double> x = white_noise(static_cast<std::size_t>(frames) * 80, 4);
  const std::vector<double> y = mlsa_synthesis(x, mc, 0.42);
  double peak = 0;
  for (double v : y) peak = std::max(peak, std::abs(v));
  EXPECT_LT(peak, 200.0);
  EXPECT_GT(peak, 1.0);
}

TEST(MlsaFilter, ResetForgetsThePast) {
  const std::vector<double> mc = {0.1, 0.9, -0.3, 0.2};
  const std::vector<double> b = mel_cepstrum_to_mlsa(mc, 0.42);
  const std::vector<double> fresh = impulse_response(mc, 0.42, 50);
  MlsaFilter filter(3, 0.42);
  for (double v : white_noise(1000, 3)) filter.filter(v, b);
  filter.reset();
  for (int n = 0; n < 50; ++n) EXPECT_EQ(filter.filter(n == 0 ? 1.0 : 0.0, b), fresh[n]) << n;
}

// Gain-only frames make the interpolated b(0) visible: y = exp(b0(n)) for x = 1.
TEST(MlsaSynthesis, InterpolatesLikeMlsadf) {
  const double ln2 = std::log(2.0);
  const std::vector<std::vector<double>> mc = {{0.0, 0.0}, {ln2, 0.0}, {ln2, 0.0}};
  const std::vector<double> ones(12, 1.0);
  MlsaSynthesisOptions every_sample{.frame_period = 4};
  const std::vector<double> y = mlsa_synthesis(ones, mc, 0.3, every_sample);
  ASSERT_EQ(y.size(), 8u);  // the last frame only ends the interpolation
  for (int n = 0; n < 4; ++n) EXPECT_NEAR(y[n], std::exp(ln2 * n / 4), 1e-14) << n;
  for (int n = 4; n < 8; ++n) EXPECT_NEAR(y[n], 2.0, 1e-14) << n;
  // -i 4: the update comes after (4 + 1) / 2 = 2 samples, by a whole frame's step.
  MlsaSynthesisOptions per_frame{.frame_period = 4, .interpolation_period = 4};
  EXPECT_THAT(
      mlsa_synthesis(ones, mc, 0.3, per_frame),
      ::testing::Pointwise(::testing::DoubleNear(1e-14), {1.0, 1.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0}));
  // Without gain the same frames pass the input through.
  MlsaSynthesisOptions no_gain{.frame_period = 4, .with_gain = false};
  EXPECT_THAT(mlsa_synthesis(ones, mc, 0.3, no_gain),
              ::testing::Pointwise(::testing::DoubleNear(1e-14), std::vector<double>(8, 1.0)));
  // A shorter input ends the output.
  EXPECT_EQ(mlsa_synthesis(std::vector<double>(5, 1.0), mc, 0.3, every_sample).size(), 5u);
}

// With constant coefficients the inverse filter undoes synthesis to rounding: R(-F) = 1/R(F).
TEST(MlsaSynthesis, InverseUndoesConstantFilter) {
  Rng rng(21);
  std::vector<double> frame(35);
  frame[0] = 0.5;
  frame[1] = 1.3;
  for (std::size_t m = 2; m < frame.size(); ++m) frame[m] = rng.normal(0.0, 0.4 / m);
  const std::vector<std::vector<double>> mc(20, frame);
  const std::vector<double> x = white_noise(19 * 80, 6);
  for (int pade : {4, 5}) {
    const MlsaSynthesisOptions options{.frame_period = 80, .pade_order = pade};
    const std::vector<double> y = mlsa_synthesis(x, mc, 0.55, options);
    const std::vector<double> back = mlsa_inverse_filtering(y, mc, 0.55, options);
    ASSERT_EQ(back.size(), x.size());
    EXPECT_LT(max_abs_difference(back, x), 1e-10) << pade;
    EXPECT_GT(max_abs_difference(y, x), 0.1);  // the filter did something
  }
}

void expect_error(const std::function<void()>& call, const std::string& message) {
  try {
    call();
    ADD_FAILURE() << "no error, expected: " << message;
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr(message));
  }
}

TEST(MlsaFilter, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> mc = {0.0, 0.5, 0.1};
  expect_error([] { MlsaFilter(2, 1.0); }, "|alpha| < 1");
  expect_error([&] { MlsaFilter(2, nan); }, "|alpha| < 1");
  expect_error([] { MlsaFilter(2, 0.4, 3); }, "Pade order must be 4 or 5, got 3");
  expect_error([] { MlsaFilter(-1, 0.4); }, "order must be at least 0");
  expect_error([] { mel_cepstrum_to_mlsa(std::vector<double>{}, 0.4); }, "empty");
  expect_error(
      [&] {
        mel_cepstrum_to_mlsa(std::vector<double>{0.0, nan}, 0.4);
      },
      "coefficient 1 is not finite");
  expect_error(
      [&] {
        MlsaFilter f(2, 0.4);
        f.filter(1.0, std::vector<double>{0.0, 0.1});
      },
      "expected 3 coefficients, got 2");
  // Far outside the Padé form's range the filter is unstable and says so.
  expect_error(
      [&] {
        MlsaFilter f(1, 0.0);
        const std::vector<double> b = {0.0, 60.0};
        for (int n = 0; n < 100000; ++n) f.filter(n == 0 ? 1.0 : 0.0, b);
      },
      "not finite");

  const std::vector<double> x(400, 1.0);
  const std::vector<std::vector<double>> frames(3, mc);
  expect_error([&] { mlsa_synthesis(x, {}, 0.4); }, "mlsa_synthesis: no mel-cepstrum frames");
  expect_error(
      [&] {
        mlsa_synthesis(x, {mc, {0.0, 0.5}}, 0.4);
      },
      "frame 1: expected 3 coefficients (as frame 0), found 2");
  expect_error(
      [&] {
        mlsa_synthesis(x, {mc, {0.0, nan, 0.0}}, 0.4);
      },
      "frame 1: coefficient 1 is not finite");
  expect_error([&] { mlsa_synthesis(x, frames, 0.4, {.frame_period = 0}); },
               "frame period must be at least 1");
  expect_error(
      [&] { mlsa_synthesis(x, frames, 0.4, {.frame_period = 80, .interpolation_period = 81}); },
      "interpolation period must be in [1, frame period 80], got 81");
  expect_error(
      [&] { mlsa_synthesis(x, frames, 0.4, {.frame_period = 80, .interpolation_period = 0}); },
      "interpolation period");
  expect_error([&] { mlsa_synthesis(x, frames, 0.4, {.pade_order = 6}); }, "Pade order");
  std::vector<double> bad_x = x;
  bad_x[17] = std::numeric_limits<double>::infinity();
  expect_error([&] { mlsa_inverse_filtering(bad_x, frames, 0.4); },
               "mlsa_inverse_filtering: input sample 17 is not finite");
  expect_error(
      [&] {
        mlsa_synthesis(x, std::vector<std::vector<double>>(3, {0.0, 1e5}), 0.0);
      },
      "mlsa_synthesis: sample ");
}

}  // namespace
}  // namespace lasyn
