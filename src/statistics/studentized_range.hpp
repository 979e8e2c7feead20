#pragma once

namespace lasyn {

// The studentized range distribution: the range of k independent standard normal means divided
// by an independent estimate of their standard deviation with df degrees of freedom (df may be
// infinite: std::numeric_limits<double>::infinity()). Tukey's HSD and the Tukey adjustment of
// pairwise contrasts read their p-values and critical values from it.
//
// The CDF integrates over the chi distribution of the standard deviation estimate by Gauss-
// Legendre quadrature (Copenhaver & Holland 1988, the method of R's ptukey); the quantile
// inverts it by the secant method from Odeh & Evans' starting value (as R's qtukey).
// Both throw Error for k < 2, df < 1 or NaN arguments; p must lie in (0, 1).
double studentized_range_cdf(double q, int k, double df);
double studentized_range_quantile(double p, int k, double df);

}  // namespace lasyn
