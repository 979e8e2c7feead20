#pragma once

// The jaw opening the tests perform: the chin, jaw and lower-lip markers straight down by
// `drop` cm, every other marker at rest (render_test, mouth_light_test, jaw_motion_test,
// shaped_head_render_test).
#include <Eigen/Core>

#include "face/face_motion.hpp"

namespace lasyn::testing_support {

// 3 x 33 marker offsets.
Eigen::Matrix3Xd jaw_drop_offsets(double drop);

// Two seconds at 100 Hz of the marker template at rest, the head still, with the jaw dropped
// from `at` seconds on.
FaceMotion jaw_drop_motion(double drop, double at);

}  // namespace lasyn::testing_support
