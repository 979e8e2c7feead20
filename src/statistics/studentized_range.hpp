#pragma once

namespace lasyn {

// The studentized range distribution: the range of k independent standard normal means divided
// by an independent estimate of their standard deviation with df degrees of freedom (df may be
// infinite: std::numeric_limits<double>::infinity()). Tukey's HSD and the Tukey adjustment of
// pairwise contrasts read their p-values and critical values from it.
//
// The CDF integrates over the chi distribution of the standard deviation estimate by composite
// Gauss-Legendre quadrature (the method of Copenhaver & Holland 1988, which R's ptukey uses),
// in log s, where that distribution stays smooth and of known width for any df; df = infinity
// is the inner integral alone. The absolute error is below 1e-12 or so (tests/integration/
// studentized_range_scipy_test.cpp measures it). The upper tail is integrated directly, so
// that small p-values keep their relative accuracy instead of being 1 minus the CDF.
// The quantile brackets the root from a Bonferroni guess and narrows it by the secant method.
// All throw Error for k < 2, df < 1 or NaN arguments; p must lie in (0, 1). q <= 0 has CDF 0.
double studentized_range_cdf(double q, int k, double df);
double studentized_range_upper_tail(double q, int k, double df);  // 1 - cdf, accurately
double studentized_range_quantile(double p, int k, double df);

}  // namespace lasyn
