#pragma once

#include <vector>

#include "core/rng.hpp"
#include "corpus/demo/laugh_plan.hpp"
#include "corpus/demo/motion_curves.hpp"
#include "face/face_motion.hpp"

namespace lasyn {

// The head's pose in the world, frame by frame, during one planned laugh of a seated subject:
// the head-frame origin near (0, 160, 0) cm, a posture that differs a little per utterance and
// wanders slowly; at each bout's onset the head is thrown back, then nods with every syllable a
// little after it sounds (the exhalation pushes the trunk), and in intense bouts the trunk
// slowly leans forward; the head rolls and turns a little while laughing. Positive pitch (the
// x rotation) tips the face down, as BVH's Rz*Rx*Ry composition implies.
std::vector<HeadPose> plan_head_motion(const LaughPlan& plan, const FrameGrid& grid, Rng& rng);

}  // namespace lasyn
