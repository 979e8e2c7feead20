#include "face/marker_set.hpp"

namespace lasyn {
namespace {

using R = FaceRegion;

// Proportions of an adult male head: bizygomatic width about 14 cm, the face plane 9-11 cm in
// front of the ears, eyes 2-3 cm above the ear line, lips 4-7 cm and chin about 10 cm below it.
// Lip markers sit on the vermilion, 2.4 cm apart vertically with the mouth closed.
constexpr std::array<MarkerInfo, kMarkerCount> kMarkers{{
    {"FOREHEAD_L", R::Forehead, true, 4.0, 8.5, 8.6},
    {"FOREHEAD_C", R::Forehead, true, 0.0, 9.0, 9.6},
    {"FOREHEAD_R", R::Forehead, true, -4.0, 8.5, 8.6},
    {"BROW_L_IN", R::Brow, false, 1.6, 5.0, 9.9},
    {"BROW_L_MID", R::Brow, false, 3.6, 5.6, 9.3},
    {"BROW_L_OUT", R::Brow, false, 5.4, 5.0, 7.8},
    {"BROW_R_IN", R::Brow, false, -1.6, 5.0, 9.9},
    {"BROW_R_MID", R::Brow, false, -3.6, 5.6, 9.3},
    {"BROW_R_OUT", R::Brow, false, -5.4, 5.0, 7.8},
    {"UNDEREYE_L", R::UnderEye, false, 3.2, 1.6, 9.2},
    {"UNDEREYE_R", R::UnderEye, false, -3.2, 1.6, 9.2},
    {"NOSE_BRIDGE", R::Nose, true, 0.0, 3.6, 10.4},
    {"NOSE_L", R::Nose, false, 1.6, -1.2, 10.6},
    {"NOSE_R", R::Nose, false, -1.6, -1.2, 10.6},
    {"CHEEKBONE_L", R::Cheek, false, 5.0, 1.0, 8.4},
    {"CHEEKBONE_R", R::Cheek, false, -5.0, 1.0, 8.4},
    {"CHEEK_L", R::Cheek, false, 4.4, -2.6, 8.8},
    {"CHEEK_R", R::Cheek, false, -4.4, -2.6, 8.8},
    {"NASOLABIAL_L", R::Nasolabial, false, 2.6, -3.4, 10.2},
    {"NASOLABIAL_R", R::Nasolabial, false, -2.6, -3.4, 10.2},
    {"MOUTH_CORNER_L", R::Mouth, false, 2.5, -5.6, 9.7},
    {"MOUTH_CORNER_R", R::Mouth, false, -2.5, -5.6, 9.7},
    {"UPPER_LIP_L", R::Mouth, false, 1.2, -4.6, 10.9},
    {"UPPER_LIP_C", R::Mouth, false, 0.0, -4.4, 11.3},
    {"UPPER_LIP_R", R::Mouth, false, -1.2, -4.6, 10.9},
    {"LOWER_LIP_L", R::Mouth, false, 1.2, -6.6, 10.6},
    {"LOWER_LIP_C", R::Mouth, false, 0.0, -6.8, 10.9},
    {"LOWER_LIP_R", R::Mouth, false, -1.2, -6.6, 10.6},
    {"CHIN_L", R::Chin, false, 1.8, -10.0, 9.4},
    {"CHIN_C", R::Chin, false, 0.0, -10.4, 9.9},
    {"CHIN_R", R::Chin, false, -1.8, -10.0, 9.4},
    {"JAW_L", R::Jaw, false, 5.6, -7.6, 6.0},
    {"JAW_R", R::Jaw, false, -5.6, -7.6, 6.0},
}};

}  // namespace

const std::array<MarkerInfo, kMarkerCount>& marker_set() { return kMarkers; }

std::optional<int> marker_index(std::string_view name) {
  for (int i = 0; i < kMarkerCount; ++i) {
    if (kMarkers[i].name == name) return i;
  }
  return std::nullopt;
}

Eigen::VectorXd neutral_template() {
  Eigen::VectorXd values(3 * kMarkerCount);
  for (int i = 0; i < kMarkerCount; ++i) {
    values.segment<3>(3 * i) << kMarkers[i].x, kMarkers[i].y, kMarkers[i].z;
  }
  return values;
}

Eigen::Matrix3Xd template_positions(const std::vector<int>& markers) {
  Eigen::Matrix3Xd points(3, static_cast<Eigen::Index>(markers.size()));
  for (std::size_t i = 0; i < markers.size(); ++i) {
    const MarkerInfo& m = kMarkers[static_cast<std::size_t>(markers[i])];
    points.col(static_cast<Eigen::Index>(i)) << m.x, m.y, m.z;
  }
  return points;
}

Eigen::VectorXd head_fit_weights(const std::vector<int>& markers) {
  Eigen::VectorXd weights(static_cast<Eigen::Index>(markers.size()));
  for (std::size_t i = 0; i < markers.size(); ++i)
    weights[static_cast<Eigen::Index>(i)] = kMarkers[static_cast<std::size_t>(markers[i])].stable;
  if (weights.sum() < 3) weights.setOnes();
  return weights;
}

}  // namespace lasyn
