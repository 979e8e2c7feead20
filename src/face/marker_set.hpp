#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string_view>
#include <vector>

namespace lasyn {

// The 33 facial markers of the corpus and their neutral template.
//
// Coordinates are centimetres in the head frame: origin midway between the ears (tragi),
// x towards the subject's left (the viewer's right when facing the subject), y up, z forward out
// of the face; right-handed. Marker names use the anatomical side: *_L is the subject's left.
inline constexpr int kMarkerCount = 33;

enum class FaceRegion { Forehead, Brow, UnderEye, Nose, Cheek, Nasolabial, Mouth, Chin, Jaw };

struct MarkerInfo {
  std::string_view name;
  FaceRegion region;
  // Rigid with the skull (forehead, nose bridge): usable to estimate the head pose.
  bool stable;
  double x, y, z;  // neutral position, cm, head frame
};

// The markers in their canonical order (the order of the corpus BVH joints and of the 99
// deformation dimensions: marker i occupies dimensions 3i, 3i+1, 3i+2).
const std::array<MarkerInfo, kMarkerCount>& marker_set();

// Index of a marker by name, or nullopt.
std::optional<int> marker_index(std::string_view name);

// The neutral template as 99 values (x0 y0 z0 x1 ...).
Eigen::VectorXd neutral_template();

// For some of the template's markers (indices into marker_set(), in the order given): their
// neutral positions, 3 x k, and weights to fit a head pose with, 1 for the stable ones and 0
// for the rest, or 1 for all of them when fewer than three are stable (a corpus without forehead
// markers: its face then steadies its head, as far as anything can).
Eigen::Matrix3Xd template_positions(const std::vector<int>& markers);
Eigen::VectorXd head_fit_weights(const std::vector<int>& markers);

}  // namespace lasyn
