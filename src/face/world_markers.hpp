#pragma once

#include <Eigen/Core>
#include <string>

#include "face/face_motion.hpp"

namespace lasyn {

// Facial motion from world-space marker trajectories (mocap without a head root: a BVH whose
// joints are the markers, or a C3D file): per frame, the head pose is the weighted rigid fit
// (fit_rigid) of the stable markers' neutral-template positions to their observed positions,
// and every marker is then expressed in that head frame.
//
// `world` is frames x 99 (marker_set() order, cm). `weights` holds one weight per marker; by
// default (empty) 1 for the stable markers (forehead, nose bridge) and 0 for the rest, whose
// motion is facial deformation and must not pull the head frame. Because the subject's stable
// markers are rigid, fitting them to the generic template rather than to the subject's own
// shape only moves the head frame by one fixed offset, the same on every frame.
// Errors name `file` and the frame.
FaceMotion face_motion_from_world_markers(const Eigen::MatrixXd& world, double frame_rate,
                                          const std::string& file,
                                          const Eigen::VectorXd& weights = {});

// Default weights described above.
Eigen::VectorXd stable_marker_weights();

}  // namespace lasyn
