#include "synth/fft.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

using cd = std::complex<double>;
using ::testing::HasSubstr;

std::vector<cd> random_points(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<cd> x(n);
  for (cd& v : x) v = {rng.normal(), rng.normal()};
  return x;
}

// The DFT by its definition in long double, exp(sign 2 pi i m / N) tabulated for m = k n mod N
// so that every angle is exact to long double rounding: an independent reference a digit or two
// better than double.
std::vector<cd> naive_dft(const std::vector<cd>& x, int sign) {
  const std::size_t n = x.size();
  const long double pi = std::numbers::pi_v<long double>;
  std::vector<std::complex<long double>> roots(n);
  for (std::size_t m = 0; m < n; ++m) {
    const long double angle = sign * 2 * pi * static_cast<long double>(m) / n;
    roots[m] = {std::cos(angle), std::sin(angle)};
  }
  std::vector<cd> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::complex<long double> sum = 0;
    for (std::size_t j = 0; j < n; ++j)
      sum += std::complex<long double>(x[j].real(), x[j].imag()) * roots[k * j % n];
    out[k] = {static_cast<double>(sum.real()), static_cast<double>(sum.imag())};
  }
  return out;
}

double max_difference(const std::vector<cd>& a, const std::vector<cd>& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

std::string error_of(std::size_t n) {
  try {
    Fft fft(n);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Outputs of unit-variance points have magnitude about sqrt(N); a radix-2 FFT's rounding error
// grows as log2 N times that. Measured up to N = 1024: at most 2.1e-16 sqrt(N) log2 N (1.4e-16
// for forward_real; the inverse, divided by N, 1e-16 sqrt(N) log2 N / N; inverse after forward
// 1.6e-15).
double tolerance(std::size_t n) {
  return 1e-15 * std::sqrt(static_cast<double>(n)) * std::max(1.0, std::log2(n));
}

TEST(Fft, ForwardMatchesTheDefinitionForEveryPowerOfTwoUpTo1024) {
  for (std::size_t n = 1; n <= 1024; n *= 2) {
    const Fft fft(n);
    EXPECT_EQ(fft.size(), n);
    const std::vector<cd> x = random_points(n, n);
    std::vector<cd> y = x;
    fft.forward(y);
    EXPECT_LT(max_difference(y, naive_dft(x, -1)), tolerance(n)) << "N = " << n;
  }
}

TEST(Fft, InverseMatchesTheDefinitionDividedByN) {
  for (std::size_t n = 1; n <= 1024; n *= 2) {
    const Fft fft(n);
    const std::vector<cd> x = random_points(n, 1000 + n);
    std::vector<cd> reference = naive_dft(x, +1);
    for (cd& v : reference) v /= static_cast<double>(n);
    std::vector<cd> y = x;
    fft.inverse(y);
    EXPECT_LT(max_difference(y, reference), tolerance(n) / static_cast<double>(n)) << "N = " << n;
  }
}

TEST(Fft, InverseUndoesForward) {
  for (std::size_t n = 1; n <= 1024; n *= 2) {
    const Fft fft(n);
    const std::vector<cd> x = random_points(n, 2000 + n);
    std::vector<cd> y = x;
    fft.forward(y);
    fft.inverse(y);
    EXPECT_LT(max_difference(y, x), 1e-15 * std::max(1.0, std::log2(n))) << "N = " << n;
  }
}

TEST(Fft, RealForwardMatchesTheDefinitionForEveryPowerOfTwoUpTo1024) {
  for (std::size_t n = 1; n <= 1024; n *= 2) {
    const Fft fft(n);
    const std::vector<cd> x = random_points(n, 3000 + n);
    std::vector<double> real(n);
    std::vector<cd> as_complex(n);
    for (std::size_t i = 0; i < n; ++i) as_complex[i] = real[i] = x[i].real();
    std::vector<cd> reference = naive_dft(as_complex, -1);
    reference.resize(n / 2 + 1);
    std::vector<cd> y(n / 2 + 1);
    fft.forward_real(real, y);
    EXPECT_LT(max_difference(y, reference), tolerance(n)) << "N = " << n;
  }
}

// The sign convention: a delay of one sample is exp(-2 pi i k / N), bin 1 turning clockwise.
TEST(Fft, ForwardOfAUnitDelayIsTheClockwisePhasor) {
  const std::size_t n = 8;
  std::vector<cd> x(n, 0.0);
  x[1] = 1;
  Fft(n).forward(x);
  EXPECT_NEAR(x[2].real(), 0, 1e-16);
  EXPECT_DOUBLE_EQ(x[2].imag(), -1);
  EXPECT_DOUBLE_EQ(x[1].real(), std::sqrt(0.5));
  EXPECT_DOUBLE_EQ(x[1].imag(), -std::sqrt(0.5));
}

TEST(Fft, RejectsSizesThatAreNotPowersOfTwo) {
  for (std::size_t n : {0u, 3u, 6u, 12u, 1000u, 1025u})
    EXPECT_THAT(error_of(n), HasSubstr("not a power of two")) << n;
  EXPECT_THAT(error_of(std::size_t{1} << 31), HasSubstr("not a power of two in 1..2^30"));
}

TEST(Fft, RejectsAnInputOfTheWrongLength) {
  const Fft fft(8);
  std::vector<cd> x(4);
  EXPECT_THROW(fft.forward(x), Error);
  std::vector<double> real(8);
  EXPECT_THROW(fft.forward_real(std::vector<double>(4), x), Error);
  try {
    fft.forward_real(real, x);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("4 bins given for the 5 of a 8-point real"));
  }
  try {
    fft.inverse(x);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("4 points given to a 8-point transform"));
  }
}

}  // namespace
}  // namespace lasyn
