#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "synth/gmm.hpp"

namespace lasyn {

// Which GMM component is which visual class (kVisualClassNames order), and the neutral face
// that implies.
//
// N is the stillest component, the one with the least total variance (trace of its
// covariance): the paper observes that the face "is quite still during the neutral pose",
// while smiles vary in strength and laughs open and close the mouth on every syllable. The
// neutral face is N's mean face, the posterior-weighted mean of the 99 head-frame marker
// coordinates. The other two are then named by their deformation magnitude from that neutral
// face: B (smile, mouth closed) the smaller, L (laugh, mouth open) the larger.
struct VisualClasses {
  std::array<int, 3> component{};     // GMM component of N, B, L
  Eigen::VectorXd neutral;            // 99: the neutral face, head frame, cm
  Eigen::MatrixXd mean_faces;         // 3 x 99: posterior-weighted mean face of N, B, L
  std::array<double, 3> spread{};     // trace of N's, B's, L's covariance (PCA space, cm^2)
  std::array<double, 3> magnitude{};  // RMS marker displacement of each mean face from
                                      // the neutral face, cm (N's is 0)

  // Posteriors reordered from component columns to class columns.
  Eigen::MatrixXd class_posteriors(const Eigen::MatrixXd& component_posteriors) const;
};

// `posteriors` are the GMM's (frames x 3 components), `markers` the head-frame markers of the
// same frames (frames x 99). Throws Error unless the GMM has exactly three components.
VisualClasses name_visual_classes(const GaussianMixture& gmm, const Eigen::MatrixXd& posteriors,
                                  const Eigen::MatrixXd& markers);

}  // namespace lasyn
