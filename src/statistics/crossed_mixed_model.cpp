#include "statistics/crossed_mixed_model.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include "core/error.hpp"

// The method. With b1, b2 ~ N(0, s^2 I), u1 = l1 b1 and u2 = l2 b2 (l = sqrt of the variance
// ratio, so that 0 is an ordinary value), V = s^2 H with H = I + l1^2 Z1 Z1' + l2^2 Z2 Z2'.
// Henderson's mixed model equations for (b1, b2, beta), bordered by y, have the matrix
//   C = [L'Z'Z L + I, L'Z'M; M'Z L, M'M],  M = [X y],  L = diag(l1 I, l2 I),
// and one Cholesky factor of C gives everything the REML criterion needs: log|H| is the log
// determinant of the random-effects block, log|X'H^-1 X| that of the X block once the random
// effects are eliminated, and r^2 = (y - X b)'H^-1 (y - X b) at the GLS estimate b the square
// of the last pivot. The
// factor with more levels ("outer") has a diagonal block (l^2 n_a + 1, one per level), which is
// eliminated analytically; the Schur complement on the other ("inner") factor, X and y is
// factored densely. C is a function of the cross-products alone, computed once, so that an
// evaluation costs O(nonzero level pairs + inner levels^3) and never touches the rows.
//
// Profiling out beta and s^2 (s^2 = r^2 / (n - p)) leaves the REML log-likelihood
//   l = -1/2 [log|H| + log|X'H^-1 X| + (n - p)(1 + log(2 pi r^2 / (n - p)))],
// which is what statsmodels' MixedLM reports as llf for a REML fit (its loglike() with
// reml=True, where H and X'H^-1 X are also taken with the residual variance factored out), and
// lme4's REML criterion is -2 l. It is even in each l_k, so Nelder-Mead searches (l1, l2)
// unconstrained and reaches the boundary l_k = 0 as an ordinary point; it stops when its
// simplex is smaller than kStepTolerance, and each ratio is then set to 0 if that is no worse.

namespace lasyn {

namespace {

constexpr double kRankTolerance = 1e-9;  // of X's column-pivoted QR, relative to the largest pivot
constexpr double kStepTolerance = 1e-7;  // Nelder-Mead's final simplex size, in sqrt-ratio units
// Variance ratios beyond 1e6 are not searched. An optimum near that bound means the likelihood
// grows without bound as s^2 -> 0: the random effects fit the data exactly.
constexpr double kLargestRoot = 1e3;
constexpr double kStartRoot = 0.5, kStartStep = 0.25;
constexpr int kMaxEvaluations = 2000;

void check_levels(const std::vector<int>& level, int levels, Eigen::Index rows, int factor) {
  const std::string name = "crossed mixed model: factor " + std::to_string(factor);
  if (Eigen::Index(level.size()) != rows)
    throw Error(name + " has " + std::to_string(level.size()) + " levels for " +
                std::to_string(rows) + " rows");
  if (levels < 1) throw Error(name + " has no levels");
  for (std::size_t i = 0; i < level.size(); ++i)
    if (level[i] < 0 || level[i] >= levels)
      throw Error(name + ": row " + std::to_string(i) + " has level " + std::to_string(level[i]) +
                  ", outside 0.." + std::to_string(levels - 1));
}

void validate(const CrossedMixedModelData& data) {
  const Eigen::Index n = data.y.size();
  if (data.x.rows() != n)
    throw Error("crossed mixed model: X has " + std::to_string(data.x.rows()) + " rows, y " +
                std::to_string(n));
  if (n <= data.x.cols())
    throw Error("crossed mixed model: " + std::to_string(n) + " rows leave no residual " +
                "degrees of freedom for " + std::to_string(data.x.cols()) + " fixed effects");
  if (!data.y.allFinite() || !data.x.allFinite())
    throw Error("crossed mixed model: y or X holds a value that is not finite");
  check_levels(data.level1, data.levels1, n, 1);
  check_levels(data.level2, data.levels2, n, 2);
}

// The ordinary least-squares fit, which also proves X of full column rank.
Eigen::VectorXd least_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x);
  qr.setThreshold(kRankTolerance);
  if (qr.rank() < x.cols())
    throw Error("crossed mixed model: X is rank-deficient (rank " + std::to_string(qr.rank()) +
                " for " + std::to_string(x.cols()) + " columns)");
  return qr.solve(y);
}

// The cross-products C is made of, for one choice of outer and inner factor.
struct CrossProducts {
  int rows = 0, fixed = 0;                   // n, p
  Eigen::VectorXd outer_count, inner_count;  // rows per level
  std::vector<int> pair_start;               // outer level a's pairs: [start[a], start[a+1])
  std::vector<int> pair_inner;               // the inner level of each pair, ascending
  std::vector<double> pair_count;            // and its number of rows
  Eigen::MatrixXd m_outer, m_inner, m_m;     // M'Zo, M'Zi, M'M with M = [X y]
  int inner_levels() const { return int(inner_count.size()); }
};

CrossProducts cross_products(const Eigen::MatrixXd& m, const std::vector<int>& outer,
                             int outer_levels, const std::vector<int>& inner, int inner_levels) {
  CrossProducts c;
  c.rows = int(m.rows());
  c.fixed = int(m.cols()) - 1;
  c.outer_count = Eigen::VectorXd::Zero(outer_levels);
  c.inner_count = Eigen::VectorXd::Zero(inner_levels);
  c.m_outer = Eigen::MatrixXd::Zero(m.cols(), outer_levels);
  c.m_inner = Eigen::MatrixXd::Zero(m.cols(), inner_levels);
  std::vector<std::pair<int, int>> pairs(m.rows());
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    c.outer_count[outer[i]] += 1;
    c.inner_count[inner[i]] += 1;
    c.m_outer.col(outer[i]) += m.row(i).transpose();
    c.m_inner.col(inner[i]) += m.row(i).transpose();
    pairs[i] = {outer[i], inner[i]};
  }
  c.m_m = m.transpose() * m;
  std::sort(pairs.begin(), pairs.end());
  c.pair_start.assign(outer_levels + 1, 0);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    if (i > 0 && pairs[i] == pairs[i - 1]) {
      c.pair_count.back() += 1;
      continue;
    }
    ++c.pair_start[pairs[i].first + 1];
    c.pair_inner.push_back(pairs[i].second);
    c.pair_count.push_back(1);
  }
  for (int a = 0; a < outer_levels; ++a) c.pair_start[a + 1] += c.pair_start[a];
  return c;
}

// The Schur complement of the outer block in C (lower triangle only), and log|outer block|.
// Each outer level a subtracts w_a v_a v_a', v_a = [inner_root Zi'Zo e_a; M'Zo e_a], whose
// nonzeros are its pairs and M's k columns; the loops touch only those.
double outer_eliminated(const CrossProducts& c, double outer_root, double inner_root,
                        Eigen::MatrixXd& s) {
  const int q = c.inner_levels(), k = c.fixed + 1;
  s.setZero(q + k, q + k);
  s.diagonal().head(q) = (inner_root * inner_root) * c.inner_count.array() + 1;
  s.bottomLeftCorner(k, q) = inner_root * c.m_inner;
  s.bottomRightCorner(k, k) = c.m_m;
  const Eigen::VectorXd pivot = (outer_root * outer_root) * c.outer_count.array() + 1;
  if (outer_root == 0) return 0;
  for (Eigen::Index a = 0; a < c.outer_count.size(); ++a) {
    const double w = outer_root * outer_root / pivot[a];
    const double* m_a = c.m_outer.col(a).data();
    for (int l = 0; l < k; ++l)
      for (int j = l; j < k; ++j) s(q + j, q + l) -= w * m_a[j] * m_a[l];
    if (inner_root == 0) continue;
    for (int i = c.pair_start[a]; i < c.pair_start[a + 1]; ++i) {
      const int b = c.pair_inner[i];
      const double wv = w * inner_root * c.pair_count[i];
      for (int j = c.pair_start[a]; j <= i; ++j)
        s(b, c.pair_inner[j]) -= wv * inner_root * c.pair_count[j];
      double* column = &s(q, b);
      for (int j = 0; j < k; ++j) column[j] -= wv * m_a[j];
    }
  }
  return pivot.array().log().sum();
}

// -2 x the REML log-likelihood at the roots, and the Cholesky factor it came from.
struct Evaluation {
  double deviance = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd factor;  // lower triangle: the Cholesky factor of the Schur complement
};

void evaluate(const CrossProducts& c, double outer_root, double inner_root, Evaluation& e) {
  e.deviance = std::numeric_limits<double>::infinity();
  if (std::abs(outer_root) > kLargestRoot || std::abs(inner_root) > kLargestRoot) return;
  const double log_det_outer = outer_eliminated(c, outer_root, inner_root, e.factor);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(e.factor);
  if (llt.info() != Eigen::Success) return;
  const int q = c.inner_levels(), p = c.fixed;
  const auto log_pivots = e.factor.diagonal().array().log();
  const double residual = e.factor(q + p, q + p) * e.factor(q + p, q + p);
  if (!(residual > 0)) return;
  const double df = c.rows - p;
  e.deviance = log_det_outer + 2 * log_pivots.head(q + p).sum() +
               df * (1 + std::log(2 * std::numbers::pi * residual / df));
}

struct Minimum {
  Eigen::VectorXd x;
  double value = 0;
  int evaluations = 0;
  bool converged = false;
};

// Nelder and Mead's simplex (reflection 1, expansion 2, contractions and shrink 1/2), until
// every vertex is within `tolerance` of the best in each coordinate.
Minimum nelder_mead(const std::function<double(const Eigen::VectorXd&)>& f,
                    const Eigen::VectorXd& start, double step, double tolerance,
                    int max_evaluations) {
  const Eigen::Index k = start.size();
  std::vector<std::pair<double, Eigen::VectorXd>> v;
  int evaluations = 0;
  const auto at = [&](const Eigen::VectorXd& x) {
    ++evaluations;
    return std::make_pair(f(x), x);
  };
  v.push_back(at(start));
  for (Eigen::Index i = 0; i < k; ++i) v.push_back(at(start + step * Eigen::VectorXd::Unit(k, i)));
  const auto by_value = [](const auto& a, const auto& b) { return a.first < b.first; };
  for (;;) {
    std::stable_sort(v.begin(), v.end(), by_value);
    double size = 0;
    for (const auto& vertex : v)
      size = std::max(size, (vertex.second - v[0].second).lpNorm<Eigen::Infinity>());
    if (size <= tolerance || evaluations >= max_evaluations)
      return {v[0].second, v[0].first, evaluations, size <= tolerance};
    Eigen::VectorXd centroid = Eigen::VectorXd::Zero(k);
    for (Eigen::Index i = 0; i < k; ++i) centroid += v[i].second / double(k);
    const Eigen::VectorXd& worst = v[k].second;
    const auto reflected = at(centroid + (centroid - worst));
    if (reflected.first < v[0].first) {
      const auto expanded = at(centroid + 2 * (centroid - worst));
      v[k] = expanded.first < reflected.first ? expanded : reflected;
    } else if (reflected.first < v[k - 1].first) {
      v[k] = reflected;
    } else {
      const bool outside = reflected.first < v[k].first;
      const auto contracted =
          at(centroid + 0.5 * ((outside ? reflected.second : worst) - centroid));
      if (contracted.first < std::min(reflected.first, v[k].first)) {
        v[k] = contracted;
      } else {
        for (Eigen::Index i = 1; i <= k; ++i)
          v[i] = at(v[0].second + 0.5 * (v[i].second - v[0].second));
      }
    }
  }
}

int used_levels(const std::vector<int>& level, int levels) {
  std::vector<bool> used(levels, false);
  for (const int l : level) used[l] = true;
  return int(std::count(used.begin(), used.end(), true));
}

// The fit's figures from the Cholesky factor at the optimum. beta is the GLS estimate
// L_xx'^-1 l_yx (plus the OLS fit the data were reduced by), and X'H^-1 X = L_xx L_xx'.
CrossedMixedModelFit fit_from_factor(const Eigen::MatrixXd& factor, int inner_levels,
                                     const Eigen::VectorXd& ols, double df) {
  const int q = inner_levels;
  const auto p = ols.size();
  const auto l_xx = factor.block(q, q, p, p).triangularView<Eigen::Lower>();
  CrossedMixedModelFit fit;
  fit.beta = ols + l_xx.transpose().solve(factor.block(q + p, q, 1, p).transpose());
  fit.residual_variance = factor(q + p, q + p) * factor(q + p, q + p) / df;
  const Eigen::MatrixXd l_inverse = l_xx.solve(Eigen::MatrixXd::Identity(p, p));
  fit.beta_covariance = fit.residual_variance * l_inverse.transpose() * l_inverse;
  return fit;
}

}  // namespace

CrossedMixedModelFit fit_crossed_mixed_model(const CrossedMixedModelData& data) {
  validate(data);
  // The criterion is invariant to y -> y - X c; working on the OLS residuals keeps r^2 from
  // being a small difference of large numbers.
  const Eigen::VectorXd ols = least_squares(data.x, data.y);
  Eigen::MatrixXd m(data.x.rows(), data.x.cols() + 1);
  m << data.x, data.y - data.x * ols;
  // Rounding leaves residuals of about 1e-16 |y| where X fits y exactly.
  if (!(m.col(m.cols() - 1).squaredNorm() > 1e-20 * data.y.squaredNorm()))
    throw Error("crossed mixed model: the fixed effects fit y exactly");

  const bool first_outer = data.levels1 >= data.levels2;
  const CrossProducts c =
      first_outer ? cross_products(m, data.level1, data.levels1, data.level2, data.levels2)
                  : cross_products(m, data.level2, data.levels2, data.level1, data.levels1);
  // A factor with one level in use shifts every row alike: its variance is not identifiable
  // (with an intercept in X, REML does not depend on it at all) and is left at 0.
  const bool free1 = used_levels(data.level1, data.levels1) > 1;
  const bool free2 = used_levels(data.level2, data.levels2) > 1;
  const auto roots = [&](const Eigen::VectorXd& x) {
    const double root1 = free1 ? x[0] : 0, root2 = free2 ? x[free1 ? 1 : 0] : 0;
    return first_outer ? std::pair(root1, root2) : std::pair(root2, root1);
  };
  Evaluation e;
  const auto deviance = [&](const Eigen::VectorXd& x) {
    const auto [outer_root, inner_root] = roots(x);
    evaluate(c, outer_root, inner_root, e);
    return e.deviance;
  };

  const Eigen::VectorXd start = Eigen::VectorXd::Constant(int(free1) + int(free2), kStartRoot);
  Minimum best = nelder_mead(deviance, start, kStartStep, kStepTolerance, kMaxEvaluations);
  // A variance at the boundary is approached, never reached, by the simplex.
  for (Eigen::Index i = 0; i < best.x.size(); ++i) {
    Eigen::VectorXd x = best.x;
    x[i] = 0;
    const double value = deviance(x);
    ++best.evaluations;
    if (value <= best.value) {
      best.x = x;
      best.value = value;
    }
  }
  if (!std::isfinite(deviance(best.x)) ||
      (best.x.size() > 0 && best.x.cwiseAbs().maxCoeff() > kLargestRoot / 2))
    throw Error(
        "crossed mixed model: the random effects fit the data exactly (the residual "
        "variance vanishes)");

  CrossedMixedModelFit fit =
      fit_from_factor(e.factor, c.inner_levels(), ols, double(m.rows() - data.x.cols()));
  const auto [outer_root, inner_root] = roots(best.x);
  const double root1 = first_outer ? outer_root : inner_root;
  const double root2 = first_outer ? inner_root : outer_root;
  fit.variance1 = root1 * root1 * fit.residual_variance;
  fit.variance2 = root2 * root2 * fit.residual_variance;
  fit.reml_log_likelihood = -best.value / 2;
  fit.evaluations = best.evaluations;
  fit.converged = best.converged;
  return fit;
}

}  // namespace lasyn
