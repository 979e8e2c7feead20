#pragma once

#include <Eigen/Core>
#include <array>
#include <string_view>
#include <vector>

#include "formats/htk_label.hpp"

namespace lasyn {

// The visual classes, in order of deformation: N (neutral), B (between: a smile, mouth closed)
// and L (laugh, mouth open). Class indices below are positions in this array.
inline constexpr std::array<std::string_view, 3> kVisualClassNames{"N", "B", "L"};

struct ClassSegment {
  int begin = 0, end = 0;  // frames [begin, end)
  int visual_class = 0;
  int frames() const { return end - begin; }
};

// Runs of equal per-frame classes, with the runs shorter than `min_frames` absorbed: the
// shortest (earliest on ties) goes first, into its neighbour when it has one or both neighbours
// share a class, otherwise into the neighbour whose class the frames' posteriors (frames x 3,
// kVisualClassNames order) favour in sum. Short runs are GMM indecision at transitions, so
// they are given to a neighbour rather than kept as segments that an HMM state could not
// model. An utterance shorter than `min_frames` becomes one segment.
std::vector<ClassSegment> class_segments(const std::vector<int>& classes,
                                         const Eigen::MatrixXd& posteriors, int min_frames);

// One label per segment, frame i spanning [i, i + 1) / frame_rate seconds.
std::vector<Label> segment_labels(const std::vector<ClassSegment>& segments, double frame_rate);

// kVisualClassNames index of a label's class; throws Error(file, ...) unless it is N, B or L.
int visual_class_index(const Label& label, const std::string& file);

// The class of every frame under labels named N, B or L (the class at the frame's centre;
// frames outside every label get -1). Throws Error(file, ...) for other names.
std::vector<int> frame_classes(const std::vector<Label>& labels, int frames, double frame_rate,
                               const std::string& file);

}  // namespace lasyn
