#pragma once

#include "core/rng.hpp"
#include "corpus/demo/laugh_plan.hpp"
#include "face/face_motion.hpp"

namespace lasyn {

// The facial motion capture of the demo corpus: what the OptiTrack session of AV-LASYN would have
// recorded while the actor laughed the planned laugh.

struct LaughFaceOptions {
  // Standard deviation of the independent Gaussian jitter of each marker coordinate in each
  // frame, cm: optical mocap's few hundredths of a centimetre. Tests set 0 to see the motion bare.
  double marker_noise_cm = 0.03;
};

// The facial motion of one planned laugh at 100 Hz: exactly round(plan.duration * 100) frames;
// markers in the head frame (cm), head pose in the world (the head-frame origin around
// (0, 160, 0) cm: a seated/standing subject), marker noise included. The face follows the plan's
// visual classes (neutral; smile with the mouth closed; smile with the jaw open and pulsing with
// the syllables), with the transitions centred on the plan's segment boundaries. Consumes one
// draw of `rng`; the result depends only on the plan, that draw and the options. Throws Error
// naming the plan when its times or levels are not finite, out of order or out of range.
FaceMotion synthesize_laugh_face(const LaughPlan& plan, Rng& rng,
                                 const LaughFaceOptions& options = {});

}  // namespace lasyn
