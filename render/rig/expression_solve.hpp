#pragma once

// The marker-to-expression solve: per frame, the weights in [0, 1] of the head's expression
// shapes that best explain the marker offsets (less what the eyelids do at the markers), by
// bounded least squares (bounded_least_squares.hpp) over the shapes' displacements at the 33
// marker vertices (expression_blend.hpp):
//
//   minimise 1/2 |A w - d|^2 + s (ridge/2 |w|^2 + symmetry/2 sum_pairs (w_l - w_r)^2
//                                 + l1 sum w + temporal/2 |w - w_prev|^2),   0 <= w <= 1,
//
// with s the mean squared norm of A's columns, so that the settings do not depend on the
// head's size or units. The ridge and the L1 term calm shapes that the markers see alike (they
// would otherwise trade off wildly); the symmetry term pairs each left shape with its mirror;
// the temporal term ties each frame to the one before. A whole performance is solved frame by
// frame from its first, which starts from the neutral face (w_prev = 0): sequential rather
// than all frames at once, because it costs one small solve per frame, warm-started, and the
// renderer can then take any frame range of the performance from the same weights.
//
// Switched off (held at 0): shapes the markers cannot see — eyeLook* (eye rotation), eyeBlink*
// (the blink model shuts the lids), tongueOut, any shape that moves no marker vertex — and the
// scene's own list. Opposing pairs (face/arkit_shapes.hpp: mouthLeft/mouthRight, jawLeft/
// jawRight, ...) cannot both be on: where the solve turns both on, the weaker is switched off
// for that frame and the frame solved again.
//
// Trust. Where the shapes leave more of the markers' motion unexplained than the capture's
// noise accounts for, the markers are doing something the shapes cannot, and shapes fitted to
// it move the skin between markers in ways the markers never asked for. With u = max(0,
// |d - A w|^2 - 99 sigma^2) / |d|^2 the share left unexplained, the weights are scaled by
// c = 1 - smoothstep((u - 0.1) / 0.2): kept whole up to u = 0.1, dropped from u = 0.3. Since
// the rig adds the interpolant of d - A(c w), this is the convex blend c (shape rig) + (1 - c)
// (marker rig), and the markers stay exact either way. The thresholds come from the ICT
// FaceKit head with each expression left out of the basis: the shapes helped where they left
// less than a tenth unexplained and hurt where they left more than a fifth; the demo corpus's
// laughs, retargeted onto that head, leave about a tenth (README, "The rig").
//
// Cross-validation. Shapes can explain every marker and still move the skin between them
// wrongly; so the weights are scaled further by the share that best predicts each marker from
// the other 32 (rig_cross_validation.hpp), the marker rig predicting by its interpolant, whose
// kernel matrix's inverse the solve is given. On the ICT FaceKit head this turns the shapes
// down where one shape stands in for a missing one (mouthLowerDown by its mirror, mouthShrugLower,
// the smiles) and leaves them whole on combinations of the head's own shapes.
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "face/arkit_shapes.hpp"
#include "formats/scene_file.hpp"
#include "render/avatar/avatar_mesh.hpp"
#include "render/rig/bounded_least_squares.hpp"
#include "render/rig/expression_blend.hpp"
#include "render/rig/rig_cross_validation.hpp"

namespace lasyn {

class ExpressionSolve {
 public:
  // Throws Error naming a setting that is negative or not finite, or an "off" name that is
  // not one of the mesh's shapes.
  // The settings are the scene's rig section (its kind is the caller's business);
  // `kernel_inverse` is the marker interpolant's (MarkerWeights::kernel_inverse).
  ExpressionSolve(const AvatarMesh& mesh, const ExpressionBlend& blend,
                  const Eigen::MatrixXd& kernel_inverse, const SceneRig& settings);

  std::size_t size() const { return active_.size(); }
  // Whether shape k takes part (not switched off).
  bool active(std::size_t k) const { return active_[k]; }

  // One frame's weights (one per shape) for offsets (3 x 33), tied to `previous`.
  Eigen::VectorXd solve(const Eigen::Matrix3Xd& offsets, const Eigen::VectorXd& previous) const;

  // A performance's weights, frame by frame from the neutral face.
  std::vector<Eigen::VectorXd> solve_sequence(const std::vector<Eigen::Matrix3Xd>& offsets) const;

 private:
  std::vector<bool> active_shapes(const AvatarMesh& mesh,
                                  const std::vector<std::optional<ArkitShape>>& canonical,
                                  const std::vector<std::string>& off) const;
  double column_scale() const;  // the mean squared norm of the active shapes' columns
  Eigen::MatrixXd regularisation(const std::vector<std::optional<ArkitShape>>& canonical,
                                 const std::vector<int>& index, double ridge,
                                 double symmetry) const;
  std::vector<bool> switched_off() const;
  BoundedLeastSquaresProblem problem(const std::vector<bool>& off) const;
  // The share c in [0, 1] of the solved weights kept (see "Trust" above).
  double trust(const Eigen::VectorXd& b, const Eigen::VectorXd& w) const;

  Eigen::MatrixXd a_, r_;
  double mu_ = 0, tau_ = 0;
  double noise_floor_ = 0;  // 99 sigma^2: the residual the capture's noise alone leaves
  std::vector<bool> active_;
  std::vector<std::pair<int, int>> opposing_;  // shape indices
  std::unique_ptr<BoundedLeastSquares> solver_;
  std::unique_ptr<RigCrossValidation> cross_validation_;
};

}  // namespace lasyn
