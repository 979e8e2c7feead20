#pragma once

// How far to trust the expression shapes in a frame, judged the way the rig is used: by how
// well each rig predicts a marker it is not given. The shapes can explain every marker well and
// still move the skin between the markers wrongly (a shape's mirror standing in for it, say);
// what happens between markers is what a held-out marker shows.
//
// For each marker m, both rigs predict m's offset from the other 32:
//   - the marker rig, by its interpolant of the other offsets. For a radial basis interpolant
//     with kernel matrix Phi the error of that prediction has a closed form (Rippa 1999, "An
//     algorithm for selecting a good value for the parameter c in radial basis function
//     interpolation"): e_m(f) = (Phi^-1 f)_m / (Phi^-1)_mm for the field f of offsets, one
//     column per axis;
//   - the hybrid, by the shapes solved without m plus the interpolant of what they leave at the
//     other markers: its error is e_m(d - A w_-m), by the same formula.
// The rig's result with weights c w is c (hybrid) + (1 - c) (marker rig) (expression_solve.hpp),
// so the held-out errors are c a_m + (1 - c) b_m with a, b the hybrid's and the marker rig's;
// the share returned is the c in [0, 1] minimising their sum of squares.
//
// The weights without m, w_-m, are first the frame's solution w moved with its active set held
// (the variables at a bound stay there): on the free set F, leaving out m's rows U' = A_mF takes
// (Q_FF - U U') delta = -U r_m, r_m = d_m - A_m w, solved through one Cholesky factoring of
// Q_FF per frame and a 3 x 3 system per marker (Woodbury). Where that takes a free weight out of
// its bounds, the active set changes without m, and the masked problem is solved from there.
// The held-out solves have the shapes switched off in the problem given (the scene's and those
// no marker sees), not those a frame's opposing pairs switch off after it: a held-out solve may
// turn both of a pair on, which only makes the shapes look a little better than they are.
#include <Eigen/Core>
#include <vector>

#include "render/rig/bounded_least_squares.hpp"

namespace lasyn {

class RigCrossValidation {
 public:
  // `problem`: the frame's bounded least squares (3 rows per marker, marker by marker);
  // `kernel_inverse`: Phi^-1 of the marker interpolant, one row and column per marker
  // (MarkerWeights::kernel_inverse). Throws Error when the sizes disagree.
  RigCrossValidation(const BoundedLeastSquaresProblem& problem,
                     const Eigen::MatrixXd& kernel_inverse);

  // The share of the shapes' weights `w` (the problem's solution for the stacked offsets b)
  // that predicts the held-out markers best.
  double shape_share(const Eigen::VectorXd& b, const Eigen::VectorXd& previous,
                     const Eigen::VectorXd& w) const;

 private:
  struct FreeSet {
    std::vector<Eigen::Index> indices;  // the weights inside their bounds, off 0
    Eigen::MatrixXd a;                  // their columns of A
    Eigen::MatrixXd q_inverse_at;       // Q_FF^-1 A_F': column block m is Q_FF^-1 U for marker m
  };
  FreeSet free_set(const Eigen::VectorXd& w) const;
  // w_-m (see the header), given w's free set and residual b - A w.
  Eigen::VectorXd weights_without(int m, const FreeSet& set, const Eigen::VectorXd& b,
                                  const Eigen::VectorXd& previous, const Eigen::VectorXd& w,
                                  const Eigen::VectorXd& residual) const;
  // e_m of the stacked offsets `field`: Phi^-1's row m applied per axis, over (Phi^-1)_mm.
  Eigen::Vector3d held_out_error(const Eigen::VectorXd& field, int m) const;

  Eigen::MatrixXd a_, q_, kernel_inverse_;
  // Rows 3m..3m+2: e_m of the shapes' displacements, so e_m(A x) = held_out_a_ x.
  Eigen::MatrixXd held_out_a_;
  Eigen::VectorXd lo_, hi_;
  std::vector<BoundedLeastSquares> without_;  // per marker: the solve without its rows
};

}  // namespace lasyn
