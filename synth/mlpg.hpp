#pragma once

// Maximum-likelihood parameter generation (MLPG) as hts_engine API 1.10 does it
// (HTS_pstream.c): for each static dimension, the trajectory c maximising the likelihood of
// [static | delta | delta-delta] = W c under per-frame Gaussians solves
//     (W' U^-1 W) c = W' U^-1 mu,
// a symmetric band system (band width 2 * widest window half-width + 1) solved by banded
// LDL' factorisation and forward/backward substitution in time linear in the frame count.
//
// Layout: means and variances are T x (d * windows) matrices, per frame [static dims | delta
// dims | delta-delta dims] as append_dynamic_features writes them and as HTS stores its
// streams. Results are T x d statics.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "synth/dynamic_features.hpp"

namespace lasyn {

// HTS_finv: 1 / variance, except that |variance| >= 1e19 gives 0 (the feature is ignored) and
// |variance| <= 1e-19 gives +-1e38.
double hts_inverse_variance(double variance);

// Global variance (GV) of one stream, as hts_engine applies it (HTS_PStream_gv_parmgen): the
// enabled frames are first scaled about their mean to variance weight * mean, then moved by 5
// Newton-like steps (step 0.1, x0.5 when hts_engine's objective rises, x1.2 when it falls).
// A dimension whose generated trajectory is flat is left as generated (hts_engine would divide
// by zero).
struct GlobalVariance {
  Eigen::VectorXd mean;  // per static dimension: the target variance of the trajectory
  // Per static dimension, the second GV parameter exactly as hts_engine holds it (gv_vari): its
  // objective is -0.5 * vari * (v - mean)^2 in the trajectory variance v, so it acts as a
  // precision.
  Eigen::VectorXd vari;
  double weight = 1.0;  // hts_engine -jm/-jf: scales `mean`
  // Per input frame, whether the frame takes part (hts_engine's gv_switch); empty: all do.
  std::vector<bool> enabled;
};

// The bare solver (HTS_PStream_mlpg without GV) on precisions (inverse variances) instead of
// variances. Window coefficients that reach frames outside [0, T) are dropped, as hts_engine's
// HTS_PStream_calc_wuw_and_wum does. Throws Error if the system is singular (a non-positive
// pivot), e.g. a dimension whose static precisions are all 0.
Eigen::MatrixXd solve_mlpg(const Eigen::MatrixXd& means, const Eigen::MatrixXd& precisions,
                           const std::vector<DeltaWindow>& windows = hts_windows());

// Precisions for a stream as HTS_PStreamSet_create sets them: hts_inverse_variance of each
// variance, except that a dynamic feature (window > 0) of a frame whose window span
// (t - left .. t + left, every offset, zero coefficients included) reaches outside [0, T) or a
// frame with present[t] false gets precision 0. Static features always keep theirs. `present`
// has one flag per frame; empty means all present.
Eigen::MatrixXd boundary_precisions(const Eigen::MatrixXd& variances,
                                    const std::vector<bool>& present,
                                    const std::vector<DeltaWindow>& windows = hts_windows());

// A continuous stream (spectrum, say): boundary_precisions then solve_mlpg, then GV if given.
Eigen::MatrixXd generate_parameters(const Eigen::MatrixXd& means, const Eigen::MatrixXd& variances,
                                    const std::vector<DeltaWindow>& windows = hts_windows(),
                                    const std::optional<GlobalVariance>& gv = std::nullopt);

// An MSD stream (log F0): only the frames with voiced[t] true are generated, as one sequence
// of those frames in order (so the result has one row per voiced frame). Dynamic features of a
// voiced frame whose window reaches an unvoiced frame or the utterance ends are ignored (see
// boundary_precisions), which, for windows of half-width 1, cuts the sequence into independent
// voiced runs. gv->enabled, if given, has one flag per input frame.
Eigen::MatrixXd generate_msd_parameters(const Eigen::MatrixXd& means,
                                        const Eigen::MatrixXd& variances,
                                        const std::vector<bool>& voiced,
                                        const std::vector<DeltaWindow>& windows = hts_windows(),
                                        const std::optional<GlobalVariance>& gv = std::nullopt);

}  // namespace lasyn
