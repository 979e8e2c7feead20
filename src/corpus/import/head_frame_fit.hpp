#pragma once

// The head pose of every frame and the markers in the head frame, from world markers: the
// template's stable markers joined by extra markers rigid with the skull (a head rig's), whose
// head-frame positions the recording itself gives.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "face/face_motion.hpp"

namespace lasyn {

// One recording's markers in world axes, cm, no NaN, frames x 3 per marker.
struct WorldMarkers {
  Eigen::MatrixXd template_markers;     // the template's markers the recording has
  std::vector<int> template_indices;    // which they are (marker_set() indices), column order
  Eigen::MatrixXd rigid;                // extra markers rigid with the skull
  Eigen::MatrixXd kept;                 // extra markers carried into the corpus
  std::vector<std::string> kept_names;  // their names, column order
};

// A quarter of the frames, those whose face is nearest its mean shape, estimate where the rigid
// and kept markers sit on the head: a marker of a head rig moves with the skull, so any frame
// would do were the first head fit exact, and the neutral ones are where the stable markers,
// fitted to a neutral template, fit best.
inline constexpr double kNeutralFraction = 0.25;

// A first fit of every frame by the template markers (head_fit_weights: the stable ones, or all
// when fewer than three are stable) places the rigid markers (mean head-frame position over the
// neutral frames); a second fits the stable and rigid markers together, weighted equally (none
// rigid: the first fit is the answer). The
// motion's markers are the template's the recording has, in marker_set() order as given, then
// the kept ones, which rest at their mean head-frame position over the neutral frames.
// Errors name `file` and the frame.
FaceMotion fit_head_frame(const WorldMarkers& world, double frame_rate, const std::string& file);

}  // namespace lasyn
