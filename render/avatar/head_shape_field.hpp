#pragma once

// The skin of the procedural head as an implicit surface: a field that is negative inside,
// roughly a signed distance in cm near the surface, and zero on the skin.
//
// Construction: smooth unions (polynomial smooth minimum, blend radius k) of ellipsoids,
// capsules, round cones and rounded boxes: the cranium and forehead, one broad midface mass
// from the cheekbones to the jaw (so the cheeks are a single convex surface), the zygomatic
// arches, brow ridges, eye lids, nose, the muzzle and lips, a mandible block tapered towards
// the chin and downwards, the chin, the ears (an auricle hollowed by scapha and concha), neck,
// shoulders and a hair cap that thins to nothing at the hairline; then shallow grooves for the
// philtrum, the mentolabial sulcus and the nasolabial folds, and a correction
//   f(p) = s(p) - sum_j c_j exp(-|p - m_j|^2 / (2 sigma^2))
// whose coefficients make f vanish at the 33 template markers m_j (a 33 x 33 Gaussian system),
// and finally the cuts, which leave the markers alone: the mouth slit and cavity behind it, so
// that the lips are separate surfaces joined only through the cavity wall, and the palpebral
// fissures, inside which the skin sinks behind the eyeball's surface so that the eye shows.
// The hairline runs y = a + b cos(phi) + c cos(2 phi) around the head, raised at the temples
// and lowered into sideburns in front of the ears (the sideburns are colour only).
#include <Eigen/Core>
#include <array>

#include "face/marker_set.hpp"
#include "render/avatar/head_parameters.hpp"

namespace lasyn {

class HeadShapeField {
 public:
  explicit HeadShapeField(const HeadParameters& p);

  float operator()(const Eigen::Vector3f& q) const;

  // Region fields (negative inside) the surface classification uses.
  float lip(const Eigen::Vector3f& q, bool upper) const;
  float cavity(const Eigen::Vector3f& q) const;
  float slit(const Eigen::Vector3f& q) const;
  // The red of the lips seen from the front: cm outside the band between the vermilion
  // borders (negative on the lips), whatever the marker correction did to the surface.
  float vermilion(const Eigen::Vector3f& q) const;
  // How far above the hairline q is (cm, positive on the scalp).
  float above_hairline(const Eigen::Vector3f& q) const;
  // The palpebral fissure of one eye in its own plane: negative inside the opening.
  float fissure(const Eigen::Vector3f& q, int side) const;

 private:
  // One lip's cross-section in the (y, z) plane at lateral offset x: an ellipse.
  struct LipSection {
    float yc, zc, ry, rz;
  };
  LipSection lip_section(float x, bool upper) const;
  float uncorrected(const Eigen::Vector3f& q) const;
  float face(const Eigen::Vector3f& q) const;
  float nose(const Eigen::Vector3f& q) const;
  float mouth_and_jaw(const Eigen::Vector3f& q) const;
  float mandible(const Eigen::Vector3f& q) const;
  float nasolabial_folds(const Eigen::Vector3f& q) const;
  float ears(const Eigen::Vector3f& q) const;
  float body(const Eigen::Vector3f& q) const;
  float hair(const Eigen::Vector3f& q, float scalp) const;
  float above_cap_line(const Eigen::Vector3f& q) const;  // above_hairline without sideburns
  float sideburn_drop(const Eigen::Vector3f& q) const;   // cm the sideburns lower it by
  float eye_cuts(const Eigen::Vector3f& q, float skin) const;

  HeadParameters p_;
  std::array<Eigen::Vector3f, 2> eyes_;
  std::array<Eigen::Vector3f, kMarkerCount> markers_;
  std::array<float, kMarkerCount> coefficients_{};
};

}  // namespace lasyn
