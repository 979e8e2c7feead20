#include "prepare/visual_label_score.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace lasyn {
namespace {

// Frames i where the class changes between frame i - 1 and frame i.
std::vector<int> boundaries(const std::vector<int>& classes) {
  std::vector<int> found;
  for (std::size_t i = 1; i < classes.size(); ++i) {
    if (classes[i] != classes[i - 1]) found.push_back(static_cast<int>(i));
  }
  return found;
}

}  // namespace

void VisualLabelScore::add(const std::vector<int>& reference, const std::vector<int>& found,
                           double frame_rate) {
  const std::size_t frames = std::min(reference.size(), found.size());
  for (std::size_t i = 0; i < frames; ++i) {
    if (reference[i] >= 0 && found[i] >= 0) ++confusion[reference[i]][found[i]];
  }
  const std::vector<int> expected = boundaries(reference), got = boundaries(found);
  reference_boundaries += expected.size();
  found_boundaries += got.size();
  if (got.empty()) {
    unmatched_boundaries += expected.size();
    return;
  }
  for (const int b : expected) {
    int nearest = std::numeric_limits<int>::max();
    for (const int g : got) nearest = std::min(nearest, std::abs(g - b));
    boundary_offsets.push_back(nearest / frame_rate);
  }
}

std::size_t VisualLabelScore::frames() const {
  std::size_t total = 0;
  for (const auto& row : confusion)
    for (const std::size_t n : row) total += n;
  return total;
}

double VisualLabelScore::agreement() const {
  std::size_t diagonal = 0;
  for (int c = 0; c < 3; ++c) diagonal += confusion[c][c];
  return frames() == 0 ? 0.0 : static_cast<double>(diagonal) / static_cast<double>(frames());
}

double VisualLabelScore::boundaries_within(double seconds) const {
  if (reference_boundaries == 0) return 1.0;
  // A hair of slack so that an offset of exactly `seconds` frames counts despite rounding.
  const auto within = std::count_if(boundary_offsets.begin(), boundary_offsets.end(),
                                    [&](double d) { return d <= seconds + 1e-9; });
  return static_cast<double>(within) / static_cast<double>(reference_boundaries);
}

}  // namespace lasyn
