#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "face/visual_segments.hpp"

namespace lasyn {

// How visual transcriptions agree with reference ones (a generated corpus's truth/visual):
// frame by frame, and boundary by boundary.
struct VisualLabelScore {
  std::array<std::array<std::size_t, 3>, 3> confusion{};  // frames [reference][found], N B L
  // For every reference boundary (a class change inside an utterance), the distance in seconds
  // to the nearest boundary found in the same utterance, when it has any.
  std::vector<double> boundary_offsets;
  std::size_t reference_boundaries = 0, found_boundaries = 0;
  std::size_t unmatched_boundaries = 0;  // reference boundaries in utterances with none found

  void add(const std::vector<int>& reference, const std::vector<int>& found, double frame_rate);
  std::size_t frames() const;
  double agreement() const;  // fraction of frames on the diagonal
  // Fraction of reference boundaries with a found boundary within `seconds`.
  double boundaries_within(double seconds) const;
};

}  // namespace lasyn
