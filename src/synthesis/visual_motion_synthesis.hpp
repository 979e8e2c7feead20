#pragma once

#include <Eigen/Core>
#include <string>

#include "face/face_motion.hpp"
#include "formats/visual_model.hpp"

namespace lasyn {

// The way back from the visual model's static features to facial motion, and the way there.
// Per frame the statics are [k PCA scores | 6 head pose features] (visual_model.hpp): the
// markers in the head frame are neutral + pca_mean + basis * scores, the head pose is
// head_pose_from_features(features, model.head_reference).
//
// Throws Error for a model whose shapes disagree (not 3 dimensions per marker, a mean or basis
// of another length), a matrix whose column count is not k + 6, no frames, or non-finite values,
// naming the row and column.
FaceMotion motion_from_visual_features(const VisualModel& model, const Eigen::MatrixXd& statics);

// The model's markers as a motion carries them: the template's rest positions for the
// template's names, the model's neutral face for the others (marker_layout).
MarkerLayout marker_layout_of(const VisualModel& model);

// The inverse, frames x (k + 6): the basis is orthonormal, so the scores are the projection of
// markers - neutral - pca_mean onto it (exact for motion the model can represent, the least-
// squares fit otherwise). Used for baselines and checks. Throws Error unless the motion's markers
// are the model's, in its order.
Eigen::MatrixXd visual_features_from_motion(const VisualModel& model, const FaceMotion& motion);

// Throws Error("`what`: ...") unless the motion has one head pose per marker row, 3 columns per
// marker of its layout, a positive frame rate and finite values throughout.
void check_face_motion(const FaceMotion& motion, const std::string& what);

}  // namespace lasyn
