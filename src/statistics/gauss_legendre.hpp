#pragma once

#include <array>

namespace lasyn {

// The 16-point Gauss-Legendre rule on [-1, 1]: exact for polynomials up to degree 31, and for
// the smooth integrands of the studentized range nearly so on panels a few of their scale
// lengths wide.
struct GaussLegendre16 {
  std::array<double, 16> nodes, weights;
};
const GaussLegendre16& gauss_legendre_16();

// The integral of f over [a, b], split into `panels` equal panels of 16 points each.
template <class F>
double integrate_panels(const F& f, double a, double b, int panels) {
  const GaussLegendre16& rule = gauss_legendre_16();
  const double half = (b - a) / (2.0 * panels);
  double sum = 0;
  for (int i = 0; i < panels; ++i) {
    const double middle = a + (2 * i + 1) * half;
    double panel = 0;
    for (std::size_t j = 0; j < rule.nodes.size(); ++j)
      panel += rule.weights[j] * f(middle + half * rule.nodes[j]);
    sum += panel * half;
  }
  return sum;
}

}  // namespace lasyn
