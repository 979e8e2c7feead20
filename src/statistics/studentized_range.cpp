#include "statistics/studentized_range.hpp"

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "statistics/gauss_legendre.hpp"

namespace lasyn {

namespace {

// Integrands are dropped where their logarithm is below this (e^-50 ~ 2e-22): far below the
// 1e-16 the sums resolve, so the cut-off costs nothing of the result.
constexpr double kNegligibleLog = -50;

double normal_upper(double x) { return 0.5 * std::erfc(x * M_SQRT1_2); }

// The range R of k standard normals (df = infinity), after Copenhaver & Holland: folding the
// integral over the largest value at w / 2,
//   P(R <= w) = erf(w / 2 sqrt 2)^k + 2k int_{w/2}^inf phi(x) b(x)^(k-1) dx,
//   P(R > w)  = 2k int_{w/2}^inf phi(x) (a(x)^(k-1) - b(x)^(k-1)) dx,
// with b = Phi(x) - Phi(x - w) and a = 2 Phi(x) - 1 (the second because the largest of k |Z|
// has density 2k phi a^(k-1)). Each tail is integrated on its own so that it keeps its
// accuracy where it is small, instead of being 1 minus the other.
double normal_range_tail(double w, int k, bool upper) {
  const double start = w / 2;
  // Beyond `end`, 2k phi(x) < e^kNegligibleLog.
  const double end = std::sqrt(2 * (std::log(2.0 * k / std::sqrt(2 * M_PI)) - kNegligibleLog));
  if (start >= end) return upper ? 0 : 1;
  const auto integrand = [&](double x) {
    const double qx = normal_upper(x), qwx = normal_upper(w - x);
    const double a = 1 - 2 * qx, c = qwx - qx, b = std::max(a - c, 0.0);
    const double density = 2 * k * std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI);
    if (!upper) return density * std::pow(b, k - 1);
    // a^(k-1) - b^(k-1) = a^(k-1) (1 - (1 - c/a)^(k-1)), exact where c << a.
    const double ratio = std::min(c / a, 1.0);
    if (ratio < 0.5)
      return -density * std::pow(a, k - 1) * std::expm1((k - 1) * std::log1p(-ratio));
    return density * (std::pow(a, k - 1) - std::pow(b, k - 1));
  };
  const double integral = integrate_panels(integrand, start, end, int(std::ceil((end - start))));
  return upper ? integral : std::pow(std::erf(start * M_SQRT1_2), k) + integral;
}

// Stirling's series of lgamma(z) - ((z - 1/2) log z - z + log(2 pi) / 2), which is tiny for
// large z while its terms are not: computing it as that difference would lose ~log(z) digits
// in the chi density's constant when df is large.
double stirling_correction(double z) {
  if (z < 20) return std::lgamma(z) - ((z - 0.5) * std::log(z) - z + 0.5 * std::log(2 * M_PI));
  const double z2 = 1 / (z * z);
  return (1.0 / 12 - z2 * (1.0 / 360 - z2 * (1.0 / 1260 - z2 / 1680))) / z;
}

// Where a concave function g is at least `level`, within [low, high]: {g >= level} is one
// interval, found by golden-section search for the maximum and bisection for the two ends.
// Empty (first > second) when g stays below level.
template <class G>
std::pair<double, double> concave_level_set(const G& g, double low, double high, double level) {
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  double a = low, b = high;
  for (int i = 0; i < 200 && b - a > 1e-12 * (1 + std::abs(a)); ++i) {
    const double c = b - ratio * (b - a), d = a + ratio * (b - a);
    if (g(c) < g(d)) {
      a = c;
    } else {
      b = d;
    }
  }
  const double peak = (a + b) / 2;
  if (g(peak) < level) return {1, 0};
  const auto edge = [&](double inside, double outside) {
    if (g(outside) >= level) return outside;
    for (int i = 0; i < 64; ++i) {
      const double middle = (inside + outside) / 2;
      (g(middle) >= level ? inside : outside) = middle;
    }
    return outside;
  };
  return {edge(peak, low), edge(peak, high)};
}

// The upper tail P(Q > q) for df degrees of freedom, Q = R / s with s = chi_df / sqrt(df)
// independent of R: int h(t) P(R > q e^t) dt over t = log s, whose density
//   h(t) = sqrt(df / pi) exp(-stirling_correction(df / 2)) exp(df (t - (e^(2t) - 1) / 2))
// is smooth and nearly normal with sd 1 / sqrt(2 df) however large df is (in s the density
// is not smooth at 0 when df < 2, and it vanishes into a spike as df grows). Where q e^t lies
// below `split`, the integrand is written as h(t) (1 - P(R <= q e^t)), the h part integrated
// exactly (the chi-square CDF), so that both integrals fall off in the tails rather than
// tending to h.
class StudentizedUpperTail {
 public:
  StudentizedUpperTail(int k, double df)
      : k_(k),
        df_(df),
        log_scale_(0.5 * std::log(df / M_PI) - stirling_correction(df / 2)),
        split_(2 * boost::math::quantile(boost::math::normal(), 1 - 0.5 / k)) {}

  double operator()(double q) const {
    if (q <= 0) return 1;
    const double t_split = std::log(split_ / q);
    const double lower_part = lower_integral(q, t_split), upper_part = upper_integral(q, t_split);
    const double below_split =
        boost::math::gamma_p(df_ / 2, df_ / 2 * std::exp(2 * std::min(t_split, 350.0)));
    return std::clamp(below_split - lower_part + upper_part, 0.0, 1.0);
  }

 private:
  double log_h(double t) const { return log_scale_ + df_ * (t - 0.5 * std::expm1(2 * t)); }
  // Left of this, log h(t) ~ log(sqrt(df / pi)) + df (t + 1/2) is below kNegligibleLog; right
  // of t = 5 it is below -df e^10 / 2.
  double left_limit() const { return (kNegligibleLog - 10) / df_ - 1; }

  // int_{-inf}^{t_split} h(t) P(R <= q e^t) dt, cut where the bound P(R <= w) <=
  // (w sqrt(2/pi))^(k-1) (every other value within w of the first) makes it negligible.
  double lower_integral(double q, double t_split) const {
    const double log_bound_at_zero = std::log(q * std::sqrt(2 / M_PI));
    const auto g = [&](double t) {
      return log_h(t) + std::min(0.0, (k_ - 1) * (t + log_bound_at_zero));
    };
    auto [from, to] = concave_level_set(g, left_limit(), 5.0, kNegligibleLog);
    to = std::min(to, t_split);
    if (from >= to) return 0;
    const double width = std::min({1.0, 4 / std::sqrt(2 * df_), 10.0 / (k_ - 1)});
    return integrate_panels(
        [&](double t) {
          return std::exp(log_h(t)) * normal_range_tail(q * std::exp(t), k_, false);
        },
        from, to, int(std::ceil((to - from) / width)));
  }

  // int_{t_split}^inf h(t) P(R > q e^t) dt, cut where the bound P(R > w) <= k (k-1) / 2
  // e^(-w^2 / 4) (some pair more than w apart) makes it negligible.
  double upper_integral(double q, double t_split) const {
    const double log_pairs = std::log(0.5 * k_ * (k_ - 1));
    const auto g = [&](double t) {
      return log_h(t) + std::min(0.0, log_pairs - 0.25 * q * q * std::exp(2 * t));
    };
    auto [from, to] = concave_level_set(g, left_limit(), 5.0, kNegligibleLog);
    from = std::max(from, t_split);
    if (from >= to) return 0;
    // The upper tail falls off like e^(-w^2/4): in t its scale is 1 / w.
    const double w_end = q * std::exp(to);
    const double width = std::min({1.0, 4 / std::sqrt(2 * df_), 3 / w_end});
    return integrate_panels(
        [&](double t) { return std::exp(log_h(t)) * normal_range_tail(q * std::exp(t), k_, true); },
        from, to, int(std::ceil((to - from) / width)));
  }

  int k_;
  double df_, log_scale_, split_;
};

void check_arguments(const char* what, double x, int k, double df) {
  const std::string where = std::string("studentized range ") + what + ": ";
  if (std::isnan(x) || std::isnan(df)) throw Error(where + "NaN argument");
  if (k < 2) throw Error(where + "needs k >= 2 means, got " + std::to_string(k));
  if (!(df >= 1)) throw Error(where + "needs df >= 1, got " + std::to_string(df));
}

// A first guess at the p quantile: Bonferroni's bound for the largest of the k (k - 1) / 2
// pairwise |t| values, sqrt(2) t_(1 - (1 - p) / (k (k - 1)), df), close for p near 1 and
// an overestimate below (the bracketing that follows corrects it).
double quantile_guess(double p, int k, double df) {
  const double tail = (1 - p) / (k * (k - 1.0));
  const double t = std::isinf(df) ? boost::math::quantile(boost::math::normal(), 1 - tail)
                                  : boost::math::quantile(boost::math::students_t(df), 1 - tail);
  return std::sqrt(2.0) * std::max(t, 0.1);
}

// Solves increasing f(q) = 0 for q > 0 from a guess: brackets the root by steps of a factor 1.5,
// then narrows the bracket by the Illinois variant of the secant method (regula falsi that
// halves the value kept on a side twice in a row, so that it converges superlinearly).
template <class F>
double increasing_root(const F& f, double guess) {
  double low = guess, high = guess, f_low = f(guess), f_high = f_low;
  while (f_low > 0 && low > 1e-300) f_high = f_low, high = low, low /= 1.5, f_low = f(low);
  while (f_high < 0 && high < 1e300) f_low = f_high, low = high, high *= 1.5, f_high = f(high);
  int last_side = 0;
  for (int i = 0; i < 200 && high - low > 1e-14 * high; ++i) {
    const double q = std::clamp(high - f_high * (high - low) / (f_high - f_low), low, high);
    const double value = f(q);
    if (value == 0) return q;
    if (value < 0) {
      low = q, f_low = value;
      if (last_side < 0) f_high /= 2;
      last_side = -1;
    } else {
      high = q, f_high = value;
      if (last_side > 0) f_low /= 2;
      last_side = 1;
    }
  }
  return f_high < -f_low ? high : low;
}

}  // namespace

double studentized_range_quantile(double p, int k, double df) {
  check_arguments("quantile", p, k, df);
  if (!(p > 0 && p < 1)) throw Error("studentized range quantile: p must lie in (0, 1)");
  // Each side solves with the tail that is accurate there.
  if (p <= 0.5)
    return increasing_root([&](double q) { return studentized_range_cdf(q, k, df) - p; },
                           quantile_guess(p, k, df));
  return increasing_root([&](double q) { return (1 - p) - studentized_range_upper_tail(q, k, df); },
                         quantile_guess(p, k, df));
}

double studentized_range_upper_tail(double q, int k, double df) {
  check_arguments("upper tail", q, k, df);
  if (q <= 0) return 1;
  if (std::isinf(df)) return normal_range_tail(q, k, true);
  return StudentizedUpperTail(k, df)(q);
}

double studentized_range_cdf(double q, int k, double df) {
  check_arguments("CDF", q, k, df);
  if (q <= 0) return 0;
  if (std::isinf(df)) return normal_range_tail(q, k, false);
  return 1 - StudentizedUpperTail(k, df)(q);
}

}  // namespace lasyn
