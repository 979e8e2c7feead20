#include "render/rig/expression_solve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/error.hpp"
#include "face/arkit_shapes.hpp"

namespace lasyn {
namespace {

// No marker sits on the eyeballs, the eyelids' edges or the tongue.
bool unseen_by_markers(ArkitShape shape) {
  switch (shape) {
    case ArkitShape::eyeLookDownLeft:
    case ArkitShape::eyeLookInLeft:
    case ArkitShape::eyeLookOutLeft:
    case ArkitShape::eyeLookUpLeft:
    case ArkitShape::eyeLookDownRight:
    case ArkitShape::eyeLookInRight:
    case ArkitShape::eyeLookOutRight:
    case ArkitShape::eyeLookUpRight:
    case ArkitShape::eyeBlinkLeft:
    case ArkitShape::eyeBlinkRight:
    case ArkitShape::tongueOut: return true;
    default: return false;
  }
}

// The shares of the markers' motion (beyond noise) left unexplained up to which the shapes are
// trusted fully, and from which not at all (see the header).
constexpr double kTrusted = 0.1, kDistrusted = 0.3;

void check_setting(double value, const char* name) {
  if (!(std::isfinite(value) && value >= 0)) {
    throw Error(
        fmt::format("expression solve: {} must be a finite number >= 0, got {}", name, value));
  }
}

// The shape of each canonical name, where the mesh has it.
std::vector<int> shape_of_canonical(const std::vector<std::optional<ArkitShape>>& canonical) {
  std::vector<int> index(kArkitShapeCount, -1);
  for (std::size_t k = 0; k < canonical.size(); ++k) {
    if (canonical[k]) index[index_of(*canonical[k])] = static_cast<int>(k);
  }
  return index;
}

}  // namespace

ExpressionSolve::ExpressionSolve(const AvatarMesh& mesh, const ExpressionBlend& blend,
                                 const Eigen::MatrixXd& kernel_inverse, const SceneRig& settings)
    : a_(blend.at_markers()) {
  check_setting(settings.ridge, "ridge");
  check_setting(settings.l1, "l1");
  check_setting(settings.symmetry, "symmetry");
  check_setting(settings.temporal, "temporal");
  check_setting(settings.marker_noise, "marker_noise");
  noise_floor_ = 3.0 * kMarkerCount * settings.marker_noise * settings.marker_noise;
  std::vector<std::optional<ArkitShape>> canonical;
  for (const ExpressionShape& shape : mesh.expressions) {
    canonical.push_back(canonical_shape(shape.name));
  }
  active_ = active_shapes(mesh, canonical, settings.off);
  const double scale = column_scale();
  const std::vector<int> index = shape_of_canonical(canonical);
  r_ = regularisation(canonical, index, settings.ridge * scale, settings.symmetry * scale);
  for (const auto& [first, second] : opposing_shapes()) {
    const int i = index[index_of(first)], j = index[index_of(second)];
    if (i >= 0 && j >= 0) opposing_.emplace_back(i, j);
  }
  mu_ = settings.l1 * scale;
  tau_ = settings.temporal * scale;
  const BoundedLeastSquaresProblem base = problem(switched_off());
  solver_ = std::make_unique<BoundedLeastSquares>(base);
  cross_validation_ = std::make_unique<RigCrossValidation>(base, kernel_inverse);
}

std::vector<bool> ExpressionSolve::active_shapes(
    const AvatarMesh& mesh, const std::vector<std::optional<ArkitShape>>& canonical,
    const std::vector<std::string>& off) const {
  const double largest = a_.cols() == 0 ? 0.0 : a_.colwise().norm().maxCoeff();
  std::vector<bool> active;
  for (Eigen::Index k = 0; k < a_.cols(); ++k) {
    active.push_back(!(canonical[k] && unseen_by_markers(*canonical[k])) &&
                     a_.col(k).norm() > 1e-9 * largest);
  }
  for (const std::string& name : off) {
    const auto found = std::find_if(mesh.expressions.begin(), mesh.expressions.end(),
                                    [&](const ExpressionShape& s) { return s.name == name; });
    if (found == mesh.expressions.end()) {
      throw Error(fmt::format("expression solve: \"{}\" (off) is not a shape of the head", name));
    }
    active[found - mesh.expressions.begin()] = false;
  }
  return active;
}

double ExpressionSolve::column_scale() const {
  double sum = 0;
  int counted = 0;
  for (Eigen::Index k = 0; k < a_.cols(); ++k) {
    if (active_[k]) sum += a_.col(k).squaredNorm(), ++counted;
  }
  return counted > 0 ? sum / counted : 1.0;
}

Eigen::MatrixXd ExpressionSolve::regularisation(
    const std::vector<std::optional<ArkitShape>>& canonical, const std::vector<int>& index,
    double ridge, double symmetry) const {
  const Eigen::Index n = a_.cols();
  Eigen::MatrixXd r = ridge * Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto mirror = canonical[k] ? mirror_shape(*canonical[k]) : std::nullopt;
    const int j = mirror ? index[index_of(*mirror)] : -1;
    if (j <= k || !active_[k] || !active_[j]) continue;
    Eigen::VectorXd difference = Eigen::VectorXd::Zero(n);
    difference[k] = 1, difference[j] = -1;
    r += symmetry * difference * difference.transpose();
  }
  return r;
}

std::vector<bool> ExpressionSolve::switched_off() const {
  std::vector<bool> off(active_.size());
  for (std::size_t k = 0; k < off.size(); ++k) off[k] = !active_[k];
  return off;
}

BoundedLeastSquaresProblem ExpressionSolve::problem(const std::vector<bool>& off) const {
  BoundedLeastSquaresProblem p;
  p.a = a_;
  p.r = r_;
  p.mu = mu_;
  p.tau = tau_;
  const auto n = static_cast<Eigen::Index>(off.size());
  p.lo = Eigen::VectorXd::Zero(n);
  p.hi = Eigen::VectorXd::Ones(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    if (off[k]) p.hi[k] = 0;
  }
  return p;
}

Eigen::VectorXd ExpressionSolve::solve(const Eigen::Matrix3Xd& offsets,
                                       const Eigen::VectorXd& previous) const {
  if (offsets.cols() != kMarkerCount) {
    throw Error(fmt::format("expression solve: offsets must be 3 x {}", kMarkerCount));
  }
  const Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(offsets.data(), offsets.size());
  Eigen::VectorXd w = solver_->solve(b, previous, previous).x;
  std::vector<Eigen::Index> held;  // the weaker of each opposing pair found both on
  // Each round switches one more shape off, so this ends after at most one round per pair.
  for (std::size_t round = 0; round < opposing_.size(); ++round) {
    const auto both_on = std::find_if(opposing_.begin(), opposing_.end(), [&](const auto& pair) {
      return w[pair.first] > 0 && w[pair.second] > 0;
    });
    if (both_on == opposing_.end()) break;
    held.push_back(w[both_on->first] < w[both_on->second] ? both_on->first : both_on->second);
    w = solver_->holding_at_lower(held).solve(b, previous, w.cwiseMin(1.0)).x;
  }
  const double kept = trust(b, w);
  if (kept == 0) return Eigen::VectorXd::Zero(w.size());
  return kept * cross_validation_->shape_share(b, previous, w) * w;
}

double ExpressionSolve::trust(const Eigen::VectorXd& b, const Eigen::VectorXd& w) const {
  const double motion = b.squaredNorm();
  if (motion == 0) return 1;
  const double unexplained = std::max(0.0, (b - a_ * w).squaredNorm() - noise_floor_) / motion;
  const double x = std::clamp((unexplained - kTrusted) / (kDistrusted - kTrusted), 0.0, 1.0);
  return 1 - x * x * (3 - 2 * x);
}

std::vector<Eigen::VectorXd> ExpressionSolve::solve_sequence(
    const std::vector<Eigen::Matrix3Xd>& offsets) const {
  std::vector<Eigen::VectorXd> weights;
  Eigen::VectorXd previous = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(active_.size()));
  for (const Eigen::Matrix3Xd& frame : offsets) {
    weights.push_back(solve(frame, previous));
    previous = weights.back();
  }
  return weights;
}

}  // namespace lasyn
