#include "synth/fft.hpp"

#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <numbers>
#include <utility>

#include "core/error.hpp"

namespace lasyn {
namespace {

constexpr const char* kWhere = "fft";
constexpr std::size_t kMaxSize = std::size_t{1} << 30;

}  // namespace

Fft::Fft(std::size_t n) {
  if (!std::has_single_bit(n) || n > kMaxSize)
    throw Error(kWhere, fmt::format("size {} is not a power of two in 1..2^30", n));
  twiddles_.resize(n / 2);
  for (std::size_t k = 0; k < n / 2; ++k) {
    const double angle = -2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
    twiddles_[k] = {std::cos(angle), std::sin(angle)};
  }
  const int bits = std::countr_zero(n);
  bit_reversed_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t r = 0;
    for (int b = 0; b < bits; ++b) r |= ((i >> b) & 1u) << (bits - 1 - b);
    bit_reversed_[i] = r;
  }
}

void Fft::forward(std::span<std::complex<double>> x) const {
  check_points(x.size(), size());
  bit_reverse(x.data());
  butterflies<false>(x.data(), size());
}

void Fft::inverse(std::span<std::complex<double>> x) const {
  check_points(x.size(), size());
  bit_reverse(x.data());
  butterflies<true>(x.data(), size());
  const double scale = 1 / static_cast<double>(x.size());
  for (std::complex<double>& v : x) v *= scale;
}

void Fft::forward_real(std::span<const double> x,
                       std::span<std::complex<double>> half_spectrum) const {
  const std::size_t n = size(), h = n / 2;
  check_points(x.size(), n);
  if (half_spectrum.size() != h + 1)
    throw Error(kWhere, fmt::format("{} bins given for the {} of a {}-point real transform",
                                    half_spectrum.size(), h + 1, n));
  if (n == 1) {
    half_spectrum[0] = x[0];
    return;
  }
  // z(m) = x(2m) + i x(2m+1) into bit-reversed order; reversing the b bits of 2m reverses the
  // b - 1 bits of m, so the N-point table serves the N/2-point transform.
  std::complex<double>* z = half_spectrum.data();
  for (std::size_t m = 0; m < h; ++m) z[bit_reversed_[2 * m]] = {x[2 * m], x[2 * m + 1]};
  butterflies<false>(z, h);
  // Z(k) = E(k) + i O(k), E and O the transforms of the even and odd samples, so E(k) =
  // (Z(k) + conj Z(h - k)) / 2, O(k) = (Z(k) - conj Z(h - k)) / 2i and X(k) = E(k) + W^k O(k).
  const std::complex<double> z0 = z[0];
  z[0] = z0.real() + z0.imag();
  z[h] = z0.real() - z0.imag();
  for (std::size_t k = 1; k <= h / 2; ++k) {
    const std::complex<double> a = z[k], b = std::conj(z[h - k]);
    const std::complex<double> even = 0.5 * (a + b), odd = std::complex<double>(0, -0.5) * (a - b);
    const std::complex<double> w = twiddles_[k];
    z[k] = even + w * odd;
    z[h - k] = std::conj(even - w * odd);
  }
}

void Fft::check_points(std::size_t given, std::size_t expected) {
  if (given != expected)
    throw Error(kWhere, fmt::format("{} points given to a {}-point transform", given, expected));
}

void Fft::bit_reverse(std::complex<double>* data) const {
  for (std::size_t i = 0; i < size(); ++i)
    if (i < bit_reversed_[i]) std::swap(data[i], data[bit_reversed_[i]]);
}

template <bool Inverse>
void Fft::butterflies(std::complex<double>* data, std::size_t points) const {
  const std::complex<double>* twiddles = twiddles_.data();
  for (std::size_t half = 1; half < points; half *= 2) {
    // W_points^(k points / 2 half) = W_N^(k N / 2 half), whatever the number of points.
    const std::size_t stride = size() / (2 * half);
    for (std::size_t start = 0; start < points; start += 2 * half) {
      for (std::size_t k = 0; k < half; ++k) {
        const std::complex<double> w = twiddles[k * stride];
        const double wi = Inverse ? -w.imag() : w.imag();
        std::complex<double>& a = data[start + k];
        std::complex<double>& b = data[start + k + half];
        // The product written out: std::complex's operator* gives the same bits for finite
        // values but checks every result for NaN (C99 Annex G), which costs 5x in this loop.
        const std::complex<double> t(w.real() * b.real() - wi * b.imag(),
                                     w.real() * b.imag() + wi * b.real());
        b = a - t;
        a += t;
      }
    }
  }
}

}  // namespace lasyn
