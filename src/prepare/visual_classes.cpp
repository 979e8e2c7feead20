#include "prepare/visual_classes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace lasyn {
namespace {

// RMS over markers of the 3-D distance between two 99-value faces.
double rms_displacement(const Eigen::VectorXd& face, const Eigen::VectorXd& neutral) {
  return std::sqrt((face - neutral).squaredNorm() / (static_cast<double>(face.size()) / 3));
}

}  // namespace

Eigen::MatrixXd VisualClasses::class_posteriors(const Eigen::MatrixXd& component_posteriors) const {
  Eigen::MatrixXd by_class(component_posteriors.rows(), 3);
  for (int c = 0; c < 3; ++c) by_class.col(c) = component_posteriors.col(component[c]);
  return by_class;
}

VisualClasses name_visual_classes(const GaussianMixture& gmm, const Eigen::MatrixXd& posteriors,
                                  const Eigen::MatrixXd& markers) {
  if (gmm.components() != 3) {
    throw Error(fmt::format("visual classes need a 3-component GMM, got {}", gmm.components()));
  }
  const Eigen::VectorXd mass = posteriors.colwise().sum().transpose();
  const Eigen::MatrixXd component_faces =
      (posteriors.transpose() * markers).array().colwise() / mass.array();

  std::array<int, 3> order{0, 1, 2};
  const auto spread = [&](int c) { return gmm.covariances[c].trace(); };
  const int n = *std::min_element(order.begin(), order.end(),
                                  [&](int a, int b) { return spread(a) < spread(b); });
  const Eigen::VectorXd neutral = component_faces.row(n).transpose();
  const auto magnitude = [&](int c) {
    return rms_displacement(component_faces.row(c).transpose(), neutral);
  };
  std::array<int, 2> others{};
  std::copy_if(order.begin(), order.end(), others.begin(), [&](int c) { return c != n; });
  if (magnitude(others[1]) < magnitude(others[0])) std::swap(others[0], others[1]);

  VisualClasses classes;
  classes.component = {n, others[0], others[1]};
  classes.neutral = neutral;
  classes.mean_faces.resize(3, markers.cols());
  for (int c = 0; c < 3; ++c) {
    const int k = classes.component[c];
    classes.mean_faces.row(c) = component_faces.row(k);
    classes.spread[c] = spread(k);
    classes.magnitude[c] = magnitude(k);
  }
  return classes;
}

}  // namespace lasyn
