#pragma once

// The face motion at any time, for a picture rate other than the capture's 100 Hz.
//
// Frame i of a FaceMotion holds the pose at t_i = i / frame_rate. Between two neighbouring
// frames i and i + 1, with w = t * frame_rate - i in [0, 1):
//   markers      m(t) = (1 - w) m_i + w m_{i+1}              (linear)
//   translation  p(t) = (1 - w) p_i + w p_{i+1}              (linear)
//   rotation     q(t) = slerp(q_i, q_{i+1}, w)               (unit quaternions, shortest arc)
// and the rotation goes back to HeadPose's Euler angles (R = Rz Rx Ry, degrees) through
// zxy_euler_degrees. Times before the first frame or after the last one take that frame
// (clamped), since the motion may end a little before or after the audio.
//
// Linear rather than Catmull-Rom: at 100 Hz the markers move a small fraction of a millimetre
// between frames, so a cubic gains nothing visible, while it overshoots at a sudden stop (a
// jaw closing on a plosive) and its 4-frame support smears the exact frame values that the
// synthesis produced. Linear interpolation never leaves the range of its two neighbours.
#include <Eigen/Core>
#include <vector>

#include "face/face_motion.hpp"

namespace lasyn {

struct FacePose {
  Eigen::VectorXd markers;  // 3 per marker of the motion's layout, cm, head frame
  HeadPose head;
};

// The pose at `t` seconds. At a frame's own time the frame is returned exactly. Throws Error
// for an empty motion, a frame rate that is not positive and finite, a marker matrix that is
// not frames x 99, or a time that is not finite.
FacePose sample_motion(const FaceMotion& motion, double t);

// The poses of video frames 0 .. frames - 1 at t_k = k / fps: frame k is shown from t_k on.
// Throws Error for fps not positive and finite or frames < 0, and as sample_motion.
std::vector<FacePose> sample_motion_at_frames(const FaceMotion& motion, double fps, int frames);

}  // namespace lasyn
