#pragma once

#include <vector>

#include "face/face_motion.hpp"

namespace lasyn {

// Per frame, the distance (in the motion's units) between the upper and lower lip's centre
// markers, UPPER_LIP_C and LOWER_LIP_C: how far the mouth is open. Empty when the motion's
// markers do not include both, as an imported corpus's need not.
std::vector<double> lip_opening(const FaceMotion& motion);

}  // namespace lasyn
