#include "corpus/demo/resonator.hpp"

#include <cmath>
#include <complex>
#include <numbers>

namespace lasyn {
namespace {

struct PolePair {
  double a, b, c;
};

// The resonator coefficients of Klatt (1980), eqs. 1-3.
PolePair pole_pair(double frequency, double bandwidth, double sample_rate) {
  const double r = std::exp(-std::numbers::pi * bandwidth / sample_rate);
  const double c = -r * r;
  const double b = 2 * r * std::cos(2 * std::numbers::pi * frequency / sample_rate);
  return {1 - b - c, b, c};
}

// 1 - B z^-1 - C z^-2 at z = e^{j omega}.
std::complex<double> denominator(double b, double c, double frequency, double sample_rate) {
  const std::complex<double> z1 = std::polar(1.0, -2 * std::numbers::pi * frequency / sample_rate);
  return 1.0 - b * z1 - c * z1 * z1;
}

}  // namespace

double analog_gain(const Resonance& r, double at) {
  const double square = r.frequency * r.frequency + r.bandwidth * r.bandwidth / 4;
  return square / std::hypot(square - at * at, r.bandwidth * at);
}

void Resonator::tune(double frequency, double bandwidth, double sample_rate) {
  const PolePair p = pole_pair(frequency, bandwidth, sample_rate);
  a_ = p.a;
  b_ = p.b;
  c_ = p.c;
}

double Resonator::gain_at(double frequency, double sample_rate) const {
  return a_ / std::abs(denominator(b_, c_, frequency, sample_rate));
}

// The antiresonator's coefficients are those of the resonator it inverts (Klatt 1980, eq. 4).
void Antiresonator::tune(double frequency, double bandwidth, double sample_rate) {
  const PolePair p = pole_pair(frequency, bandwidth, sample_rate);
  a_ = 1 / p.a;
  b_ = -p.b / p.a;
  c_ = -p.c / p.a;
}

double Antiresonator::gain_at(double frequency, double sample_rate) const {
  // a_ (1 + (b_/a_) z^-1 + (c_/a_) z^-2) = (1 - B z^-1 - C z^-2) / A.
  return std::abs(denominator(-b_ / a_, -c_ / a_, frequency, sample_rate)) * a_;
}

}  // namespace lasyn
