#include "synthesis/visual_motion_synthesis.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "face/head_pose_features.hpp"

namespace lasyn {
namespace {

void check_model(const VisualModel& model) {
  const std::string where = "visual model";
  const auto coordinates = static_cast<Eigen::Index>(3 * model.markers.size());
  if (model.neutral.size() != coordinates) {
    throw Error(where, fmt::format("neutral has {} values, expected {} (3 per marker)",
                                   model.neutral.size(), coordinates));
  }
  if (model.pca_mean.size() != coordinates) {
    throw Error(where, fmt::format("pca mean has {} values, expected {}", model.pca_mean.size(),
                                   coordinates));
  }
  if (model.pca_basis.rows() != coordinates) {
    throw Error(where, fmt::format("pca basis has {} rows, expected {}", model.pca_basis.rows(),
                                   coordinates));
  }
  if (!std::isfinite(model.frame_rate) || model.frame_rate <= 0) {
    throw Error(where, "frame rate is not positive");
  }
  if (!model.pca_basis.allFinite() || !model.neutral.allFinite() || !model.pca_mean.allFinite()) {
    throw Error(where, "the neutral face, pca mean or basis has non-finite values");
  }
  const Eigen::Matrix3d& r = model.head_reference;
  if (!r.allFinite() || !(r.transpose() * r).isIdentity(1e-6) || r.determinant() <= 0) {
    throw Error(where, "head reference is not a rotation");
  }
}

// The first non-finite entry, so that the message can say where it is.
void check_finite(const Eigen::MatrixXd& m, const std::string& where) {
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (!std::isfinite(m(r, c))) {
        throw Error(where, fmt::format("row {}, column {}: value is not finite", r, c));
      }
    }
  }
}

}  // namespace

MarkerLayout marker_layout_of(const VisualModel& model) {
  return marker_layout(model.markers, Eigen::Map<const Eigen::Matrix3Xd>(model.neutral.data(), 3,
                                                                         model.neutral.size() / 3));
}

void check_face_motion(const FaceMotion& motion, const std::string& what) {
  if (!std::isfinite(motion.frame_rate) || motion.frame_rate <= 0) {
    throw Error(what, "frame rate is not positive");
  }
  if (motion.markers.cols() != motion.layout.coordinates()) {
    throw Error(what, fmt::format("markers have {} columns, expected {} (3 per marker)",
                                  motion.markers.cols(), motion.layout.coordinates()));
  }
  if (static_cast<std::size_t>(motion.markers.rows()) != motion.head.size()) {
    throw Error(what, fmt::format("{} marker frames but {} head poses", motion.markers.rows(),
                                  motion.head.size()));
  }
  check_finite(motion.markers, what + " markers");
  for (std::size_t t = 0; t < motion.head.size(); ++t) {
    const HeadPose& pose = motion.head[t];
    if (!pose.translation.allFinite() || !pose.rotation_deg.allFinite()) {
      throw Error(what, fmt::format("head pose of frame {} is not finite", t));
    }
  }
}

FaceMotion motion_from_visual_features(const VisualModel& model, const Eigen::MatrixXd& statics) {
  check_model(model);
  const std::string where = "visual features";
  const int k = model.components();
  if (statics.cols() != model.static_size()) {
    throw Error(where, fmt::format("{} columns, expected {} ({} PCA scores and 6 head pose values)",
                                   statics.cols(), model.static_size(), k));
  }
  if (statics.rows() == 0) throw Error(where, "no frames");
  check_finite(statics, where);

  FaceMotion motion;
  motion.frame_rate = model.frame_rate;
  motion.layout = marker_layout_of(model);
  const Eigen::VectorXd rest = model.neutral + model.pca_mean;
  motion.markers = (statics.leftCols(k) * model.pca_basis.transpose()).rowwise() + rest.transpose();
  motion.head.reserve(static_cast<std::size_t>(statics.rows()));
  for (Eigen::Index t = 0; t < statics.rows(); ++t) {
    const HeadPoseVector features = statics.row(t).tail<kHeadPoseFeatures>().transpose();
    motion.head.push_back(head_pose_from_features(features, model.head_reference));
  }
  return motion;
}

Eigen::MatrixXd visual_features_from_motion(const VisualModel& model, const FaceMotion& motion) {
  check_model(model);
  check_face_motion(motion, "face motion");
  if (motion.frames() == 0) throw Error("face motion", "no frames");
  if (motion.layout.names != model.markers)
    throw Error("face motion", "its markers are not the visual model's");
  const int k = model.components();
  const Eigen::VectorXd rest = model.neutral + model.pca_mean;
  Eigen::MatrixXd statics(motion.markers.rows(), model.static_size());
  statics.leftCols(k) = (motion.markers.rowwise() - rest.transpose()) * model.pca_basis;
  for (std::size_t t = 0; t < motion.frames(); ++t) {
    statics.row(static_cast<Eigen::Index>(t)).tail<kHeadPoseFeatures>() =
        head_pose_features(motion.head[t], model.head_reference).transpose();
  }
  return statics;
}

}  // namespace lasyn
