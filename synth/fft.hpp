#pragma once

// The discrete Fourier transform of a power-of-two number of points, N = 2^b:
//   forward: X(k) = sum_n x(n) exp(-2 pi i k n / N),
//   inverse: x(n) = (1 / N) sum_k X(k) exp(+2 pi i k n / N),
// so inverse(forward(x)) = x up to rounding. Both work in place, radix-2 decimation in time:
// the input permuted into bit-reversed order, then b stages of butterflies, stage s combining
// pairs 2^s apart with the twiddles exp(-+2 pi i k / 2^(s+1)) = W^(k N / 2^(s+1)), W =
// exp(-2 pi i / N), read from one table of W^k, k < N / 2. The arithmetic (table, order of the
// butterflies, t = W^j x(b), x(b) = x(a) - t, x(a) = x(a) + t) is fixed, so a transform of the
// same input gives the same bits on every call; the mel-cepstral and spectral-envelope analyses
// depend on that to stay bitwise reproducible.
//
// forward_real transforms N real points in half the work: X(0..N/2) (the rest is conj X(N - k))
// from one N/2-point complex transform of z(m) = x(2m) + i x(2m+1), whose even and odd parts
// E, O combine as X(k) = E(k) + W^k O(k). Its rounding differs from forward's on the same
// points (within a few ulps of the largest bin).
//
// One instance holds the tables for one N and is read-only while transforming, so threads may
// share it.

#include <complex>
#include <cstddef>
#include <span>
#include <vector>

namespace lasyn {

class Fft {
 public:
  // Throws lasyn::Error unless n is a power of two (1 included) no larger than 2^30.
  explicit Fft(std::size_t n);

  std::size_t size() const { return bit_reversed_.size(); }

  // Both throw lasyn::Error unless x holds size() points.
  void forward(std::span<std::complex<double>> x) const;
  void inverse(std::span<std::complex<double>> x) const;
  // X(0) .. X(N/2) of size() real points into half_spectrum (size() / 2 + 1 bins). Throws
  // lasyn::Error on other lengths.
  void forward_real(std::span<const double> x, std::span<std::complex<double>> half_spectrum) const;

 private:
  static void check_points(std::size_t given, std::size_t expected);
  void bit_reverse(std::complex<double>* data) const;
  // The b stages on `points` (size() or size() / 2) bit-reversed points.
  template <bool Inverse>
  void butterflies(std::complex<double>* data, std::size_t points) const;

  std::vector<std::complex<double>> twiddles_;  // W^k, k < N / 2
  std::vector<std::size_t> bit_reversed_;       // index i with its b bits reversed
};

}  // namespace lasyn
