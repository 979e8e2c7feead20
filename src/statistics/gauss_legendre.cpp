#include "statistics/gauss_legendre.hpp"

#include <cmath>

namespace lasyn {

namespace {

struct Legendre {
  double value, derivative;
};

// P_n(x) and P_n'(x) by the three-term recurrence.
Legendre legendre(int n, double x) {
  double previous = 1, current = x;
  for (int m = 2; m <= n; ++m) {
    const double next = ((2 * m - 1) * x * current - (m - 1) * previous) / m;
    previous = current;
    current = next;
  }
  return {current, n * (x * current - previous) / (x * x - 1)};
}

// The roots of P_16 by Newton's method from Tricomi's estimates cos(pi (i + 3/4) / (n + 1/2)),
// which lie close enough that each converges to its own root; weights 2 / ((1 - x^2) P'(x)^2).
GaussLegendre16 make_rule() {
  constexpr int n = 16;
  const double pi = std::acos(-1.0);
  GaussLegendre16 rule;
  for (int i = 0; i < n; ++i) {
    double x = std::cos(pi * (i + 0.75) / (n + 0.5));
    for (int iteration = 0; iteration < 100; ++iteration) {
      const Legendre p = legendre(n, x);
      const double step = p.value / p.derivative;
      x -= step;
      if (std::abs(step) < 1e-17) break;
    }
    const double derivative = legendre(n, x).derivative;
    rule.nodes[i] = x;
    rule.weights[i] = 2 / ((1 - x * x) * derivative * derivative);
  }
  return rule;
}

}  // namespace

const GaussLegendre16& gauss_legendre_16() {
  static const GaussLegendre16 rule = make_rule();
  return rule;
}

}  // namespace lasyn
