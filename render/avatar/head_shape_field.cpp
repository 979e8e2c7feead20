#include "render/avatar/head_shape_field.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace lasyn {
namespace {

using V = Eigen::Vector3f;

// Ellipsoid distance bound: exact on the surface, a good approximation near it.
float ellipsoid(const V& p, const V& c, const V& r) {
  const V d = p - c;
  const float k0 = d.cwiseQuotient(r).norm();
  const float k1 = d.cwiseQuotient(r.cwiseProduct(r)).norm();
  return k1 > 1e-6f ? k0 * (k0 - 1) / k1 : -r.minCoeff();
}

float sphere(const V& p, const V& c, float r) { return (p - c).norm() - r; }

// A capsule whose radius varies linearly from ra at a to rb at b.
float cone(const V& p, const V& a, const V& b, float ra, float rb) {
  const V ab = b - a;
  const float t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f);
  return (p - (a + t * ab)).norm() - (ra + t * (rb - ra));
}

float round_box(const V& p, const V& c, const V& half, float r) {
  const V q = (p - c).cwiseAbs() - half;
  return q.cwiseMax(0.0f).norm() + std::min(q.maxCoeff(), 0.0f) - r;
}

// max(t, 0) rounded over about 1 cm, so that a taper starting at t = 0 draws no crease.
float ramp(float t) { return 0.5f * (t + std::sqrt(t * t + 1)); }

// A 2-d ellipse's distance bound in the (y, z) plane.
float ellipse_yz(float dy, float dz, float ry, float rz) {
  const float k0 = std::hypot(dy / ry, dz / rz);
  const float k1 = std::hypot(dy / (ry * ry), dz / (rz * rz));
  return k1 > 1e-6f ? k0 * (k0 - 1) / k1 : -std::min(ry, rz);
}

// Polynomial smooth minimum: blends over a band of width k.
float smin(float a, float b, float k) {
  const float h = std::max(k - std::abs(a - b), 0.0f) / k;
  return std::min(a, b) - 0.25f * h * h * k;
}
float smax(float a, float b, float k) { return -smin(-a, -b, k); }

// Bilateral features are modelled on the subject's left and mirrored.
V mirrored(const V& p) { return {std::abs(p.x()), p.y(), p.z()}; }

constexpr float kSigma = 0.9f;  // cm, reach of each marker's correction

}  // namespace

HeadShapeField::HeadShapeField(const HeadParameters& p) : p_(p) {
  eyes_ = {eye_centre(p, 1), eye_centre(p, -1)};
  for (int m = 0; m < kMarkerCount; ++m) {
    const MarkerInfo& info = marker_set()[m];
    markers_[m] =
        V(static_cast<float>(info.x), static_cast<float>(info.y), static_cast<float>(info.z));
  }
  Eigen::MatrixXd gram(kMarkerCount, kMarkerCount);
  Eigen::VectorXd residual(kMarkerCount);
  for (int i = 0; i < kMarkerCount; ++i) {
    residual[i] = uncorrected(markers_[i]);
    for (int j = 0; j < kMarkerCount; ++j) {
      gram(i, j) = std::exp(-(markers_[i] - markers_[j]).squaredNorm() / (2 * kSigma * kSigma));
    }
  }
  const Eigen::VectorXd c = gram.ldlt().solve(residual);
  for (int m = 0; m < kMarkerCount; ++m) coefficients_[m] = static_cast<float>(c[m]);
}

float HeadShapeField::operator()(const V& q) const {
  float d = uncorrected(q);
  for (int m = 0; m < kMarkerCount; ++m) {
    const float r2 = (q - markers_[m]).squaredNorm();
    if (r2 < 25 * kSigma * kSigma) d -= coefficients_[m] * std::exp(-r2 / (2 * kSigma * kSigma));
  }
  d = smax(d, -smin(slit(q), cavity(q), 0.3f), 0.08f);
  return eye_cuts(q, d);
}

float HeadShapeField::uncorrected(const V& q) const {
  // Far from the head only the body matters, and a bound is enough to give the sign.
  const float bound = ellipsoid(q, V(0, 0.5f, 1.0f), V(10.0f, 15.5f, 14.0f));
  float head = bound > 2.5f ? bound : smin(face(q), nose(q), 0.6f);
  if (bound <= 2.5f) {
    head = smin(head, mouth_and_jaw(q), 0.9f);
    head = smin(head, ears(q), 0.4f);
    head = smax(head, -nasolabial_folds(q), 0.15f);
  }
  return smin(head, body(q), 2.5f);
}

float HeadShapeField::face(const V& q) const {
  const V m = mirrored(q);
  const float w = static_cast<float>(p_.head_width), l = static_cast<float>(p_.head_length);
  const float crown = static_cast<float>(p_.crown_height);
  const float cranium = ellipsoid(q, V(0, 3.2f, -0.4f), V(0.5f * w, crown - 3.2f, 0.5f * l));
  const float scalp = smin(cranium, ellipsoid(q, V(0, 6.6f, 3.2f), V(7.0f, 5.8f, 7.0f)), 3.0f);
  // The midface: one broad convex mass from the cheekbones down to the jaw, so that the cheeks
  // are a single smooth surface.
  float d = smin(scalp, ellipsoid(q, V(0, -1.5f, 4.0f), V(6.8f, 4.5f, 6.3f)), 2.5f);
  const float cb = 0.8f + 0.2f * static_cast<float>(p_.cheekbone);
  d = smin(d, ellipsoid(m, V(3.0f, 1.2f, 7.6f), V(1.8f, 1.1f, 1.8f)), 1.2f);
  d = smin(d, ellipsoid(m, V(4.5f, 1.2f, 6.6f), cb * V(1.7f, 1.2f, 1.65f)), 1.2f);
  // The zygomatic arch, which makes the face widest at the cheekbones.
  d = smin(d, cone(m, V(5.2f, 1.0f, 6.3f), V(6.5f, 0.6f, 2.0f), 0.8f * cb, 0.75f * cb), 1.2f);
  const float b = static_cast<float>(p_.brow_ridge);
  const float brow =
      std::min(cone(m, V(0.9f, 5.05f, 9.0f), V(3.6f, 5.35f, 8.45f), 0.62f * b, 0.6f * b),
               cone(m, V(3.6f, 5.35f, 8.45f), V(5.5f, 4.7f, 6.65f), 0.6f * b, 0.5f * b));
  d = smin(d, brow, 1.0f);
  // The orbit's hollow under the brow, then the lids bulging over the eyeball.
  const V eye = eyes_[0];
  d = smax(d, -ellipsoid(m, V(eye.x(), eye.y() - 0.05f, 9.6f), V(1.9f, 1.3f, 1.5f)), 0.8f);
  d = smin(d, sphere(m, eye, static_cast<float>(p_.eye_radius) + 0.22f), 0.5f);
  return smin(d, hair(q, scalp), 0.4f);
}

float HeadShapeField::nose(const V& q) const {
  const V m = mirrored(q);
  const float tip = static_cast<float>(p_.nose_tip_size);
  const float tip_z = 10.75f + static_cast<float>(p_.nose_projection) - tip;
  float d = cone(q, V(0, 4.3f, 9.7f), V(0, -0.4f, tip_z - 0.25f), 0.5f, 0.6f);
  d = smin(d, sphere(q, V(0, -0.85f, tip_z), tip), 0.6f);
  d = smin(d, ellipsoid(m, V(1.0f, -1.35f, 10.75f), V(0.62f, 0.58f, 0.8f)), 0.8f);
  d = smin(d, ellipsoid(q, V(0, -1.7f, 11.0f), V(0.9f, 0.6f, 1.2f)), 0.4f);
  return smax(d, -ellipsoid(m, V(0.55f, -2.05f, 11.45f), V(0.3f, 0.22f, 0.45f)), 0.15f);
}

HeadShapeField::LipSection HeadShapeField::lip_section(float x, bool upper) const {
  const float half = kMouthHalfWidth + 0.25f;
  const float u = std::clamp(x / half, -1.0f, 1.0f);
  const float f = std::max(std::sqrt(1 - u * u), 0.15f);
  const float full = static_cast<float>(p_.lip_fullness);
  LipSection s;
  // The red is about 0.9 cm high above the stomion and 1.1 cm below it at the centre and thins
  // faster than the lips' depth towards the corners: it ends in points there, so the corners
  // lead when a smile pulls them up and back, and the lower lip does not hang.
  s.ry = (upper ? 0.6f * std::pow(f, 1.3f) : 0.6f * f) * full + 0.05f;
  s.rz = (upper ? 0.85f : 0.8f) * full * std::sqrt(f) + 0.05f;
  s.yc = upper ? lip_line_y(u * half) + 0.66f * s.ry : lip_line_y(u * half) - 0.98f * s.ry;
  s.zc = (upper ? 10.5f : 10.25f) - 0.13f * u * half * u * half;
  return s;
}

float HeadShapeField::lip(const V& q, bool upper) const {
  const LipSection s = lip_section(q.x(), upper);
  const float outside = std::abs(q.x()) - kMouthHalfWidth - 0.25f;
  return std::max(ellipse_yz(q.y() - s.yc, q.z() - s.zc, s.ry, s.rz), outside);
}

float HeadShapeField::vermilion(const V& q) const {
  // The tubes' top and bottom, with the cupid's bow: the upper border peaks either side of
  // the philtrum and dips at its groove.
  const float x = q.x();
  const float bow = 0.1f * std::exp(-std::pow((std::abs(x) - 0.5f) / 0.35f, 2.0f)) -
                    0.08f * std::exp(-x * x / 0.05f);
  const LipSection up = lip_section(x, true), low = lip_section(x, false);
  const float top = up.yc + up.ry + bow, bottom = low.yc - low.ry;
  // Narrowing into the corners, where the red ends in a point.
  const float across =
      std::max(q.y() - top, bottom - q.y()) + 0.8f * std::max(std::abs(x) - 1.6f, 0.0f);
  return std::max({across, std::abs(x) - kMouthHalfWidth, 9.0f - q.z()});
}

float HeadShapeField::mouth_and_jaw(const V& q) const {
  const V m = mirrored(q);
  // The muzzle over the dental arches carries the lips, which blend into it broadly.
  float d = ellipsoid(q, V(0, -4.8f, 7.4f), V(3.8f, 3.1f, 3.5f));
  d = smin(d, ellipsoid(q, V(0, -2.9f, 8.4f), V(3.2f, 1.6f, 2.25f)), 1.0f);
  d = smin(d, std::min(lip(q, true), lip(q, false)), 0.6f);
  // The philtrum: a shallow groove between two low ridges from the nose to the cupid's bow.
  d = smin(d, cone(m, V(0.4f, -2.6f, 10.82f), V(0.5f, -4.0f, 10.86f), 0.1f, 0.1f), 0.2f);
  d = smax(d, -ellipsoid(q, V(0, -3.3f, 11.22f), V(0.28f, 0.85f, 0.45f)), 0.12f);
  const float chin = static_cast<float>(p_.chin_size);
  d = smin(d, ellipsoid(q, V(0, -9.8f, 8.6f), chin * V(2.2f, 1.45f, 1.3f)), 1.0f);
  // The mentolabial sulcus: the shallow groove that sets the chin off below the lower lip.
  d = smax(d, -ellipsoid(q, V(0, -8.1f, 10.45f), V(1.9f, 0.45f, 0.55f)), 0.4f);
  return smin(d, mandible(q), 1.5f);
}

float HeadShapeField::mandible(const V& q) const {
  // A rounded block, square at the angles and narrowing towards the chin and downwards, so
  // that the jawline runs straight from below the ear to the chin.
  const float half = 0.5f * static_cast<float>(p_.jaw_width) - 2.8f;
  const float taper = (1 + 0.22f * ramp(q.z() - 6.6f)) * (1 + 0.22f * ramp(-8.6f - q.y()));
  const V t(q.x() * taper, q.y(), q.z());
  return round_box(t, V(0, -7.0f, 3.0f), V(half, 1.0f, 2.9f), 3.0f);
}

float HeadShapeField::nasolabial_folds(const V& q) const {
  // A groove about 1 mm deep from beside the nostril wing to beyond the mouth corner: a tube
  // running just outside the skin along the fold.
  const V m = mirrored(q);
  const std::array<V, 4> line{V(2.3f, -2.6f, 10.39f), V(2.6f, -3.4f, 10.3f), V(2.85f, -4.4f, 9.74f),
                              V(3.1f, -5.4f, 9.21f)};
  float d = cone(m, line[0], line[1], 0.12f, 0.2f);
  for (int i = 1; i + 1 < 4; ++i)
    d = std::min(d, cone(m, line[i], line[i + 1], 0.2f, 0.2f - 0.06f * i));
  return d;
}

float HeadShapeField::ears(const V& q) const {
  const V m = mirrored(q);
  const float len = static_cast<float>(p_.ear_length);
  const V pe = m - V(7.75f, 0.5f, -0.9f);
  // Turned so the rim stands off the head behind, and tilted back at the top.
  const float yaw = 0.45f, pitch = 0.26f;
  const float x1 = std::cos(yaw) * pe.x() + std::sin(yaw) * pe.z();
  const float z1 = -std::sin(yaw) * pe.x() + std::cos(yaw) * pe.z();
  const float y2 = std::cos(pitch) * pe.y() + std::sin(pitch) * z1;
  const float z2 = -std::sin(pitch) * pe.y() + std::cos(pitch) * z1;
  const V local(x1, y2, z2);
  // A flat auricle whose outer face is hollowed twice: the shallow scapha inside the helix
  // rim above, the deep concha bowl in front of it, above the lobe.
  const float ear = ellipsoid(local, V::Zero(), V(0.5f, 0.5f * len, 0.3f * len));
  const float scapha =
      ellipsoid(local, V(0.62f, 0.06f * len, -0.02f * len), V(0.35f, 0.37f * len, 0.22f * len));
  const float concha =
      ellipsoid(local, V(0.5f, -0.07f * len, 0.05f * len), V(0.55f, 0.17f * len, 0.14f * len));
  return smax(smax(ear, -scapha, 0.15f), -concha, 0.2f);
}

float HeadShapeField::body(const V& q) const {
  const float r = static_cast<float>(p_.neck_radius);
  const float s = static_cast<float>(p_.shoulder_width);
  const V n(q.x() * 1.03f, q.y(), q.z());
  const float neck = cone(n, V(0, -2.0f, -1.2f), V(0, -24.0f, -1.0f), r, r);
  const V m = mirrored(q);
  float torso = cone(m, V(2.0f, -19.5f, -1.6f), V(0.5f * s - 4.5f, -24.0f, -1.8f), 5.2f, 4.6f);
  torso =
      smin(torso, round_box(q, V(0, -30.5f, -1.2f), V(0.5f * s - 8.0f, 6.5f, 4.8f), 4.0f), 3.0f);
  torso = smax(torso, -(q.y() + 33.0f), 1.0f);
  return smin(neck, torso, 5.0f);
}

float HeadShapeField::above_hairline(const V& q) const {
  return above_cap_line(q) + sideburn_drop(q);
}

float HeadShapeField::above_cap_line(const V& q) const {
  // y = a + b cos(phi) + c cos(2 phi) through the forehead (phi = 0), above the ears
  // (phi = 90 degrees) and the nape (phi = 180 degrees), raised at the temples into the
  // slight M of an adult male hairline.
  const float front = static_cast<float>(p_.hairline_height), side = 5.2f, back = -2.5f;
  const float b = 0.5f * (front - back);
  const float a = 0.5f * (0.5f * (front + back) + side);
  const float c = 0.5f * (front + back) - a;
  const float phi = std::atan2(q.x(), q.z() - 1.0f);
  const float temples = 0.9f * std::exp(-std::pow((std::abs(phi) - 0.62f) / 0.2f, 2.0f));
  return q.y() - (a + b * std::cos(phi) + c * std::cos(2 * phi) + temples);
}

float HeadShapeField::sideburn_drop(const V& q) const {
  // Just in front of the ear, down to about its middle.
  const float phi = std::abs(std::atan2(q.x(), q.z() - 1.0f));
  return 5.0f * std::exp(-std::pow((phi - 1.5f) / 0.12f, 2.0f));
}

float HeadShapeField::hair(const V& q, float scalp) const {
  // The cap thins to nothing at the hairline, so the skin runs into the hair without a step.
  // The sideburns are colour only: the cap's line decides where it thickens.
  const float t = std::clamp((above_cap_line(q) + 0.3f) / 2.3f, 0.0f, 1.0f);
  return scalp - static_cast<float>(p_.hair_thickness) * t * t * (3 - 2 * t);
}

float HeadShapeField::cavity(const V& q) const {
  // Tall enough behind the lips for the teeth and gums, widening further back.
  const float front = round_box(q, V(0, -5.55f, 8.1f), V(1.9f, 0.95f, 0.5f), 0.6f);
  return smin(front, ellipsoid(q, V(0, -5.8f, 6.2f), V(2.8f, 1.9f, 2.6f)), 0.8f);
}

float HeadShapeField::slit(const V& q) const {
  const float u = std::min(std::abs(q.x()) / kMouthHalfWidth, 1.0f);
  const float gap = static_cast<float>(p_.mouth_gap) * (0.35f + 0.65f * std::sqrt(1 - u * u));
  const float d = std::max(std::abs(q.y() - lip_line_y(q.x())) - 0.5f * gap,
                           std::abs(q.x()) - kMouthHalfWidth - 0.05f);
  return std::max(d, 9.0f - q.z());
}

float HeadShapeField::fissure(const V& q, int side) const {
  const V e = eyes_[side > 0 ? 0 : 1];
  const float w = eye_fissure_half_width(p_);
  const float x = (q.x() - e.x()) * static_cast<float>(side), y = q.y() - e.y();
  const auto [upper, lower] = lid_margins(p_, x);
  return std::max(std::abs(x) - w, std::max(y - upper, lower - y));
}

float HeadShapeField::eye_cuts(const V& q, float skin) const {
  for (int s = 0; s < 2; ++s) {
    const V pe = q - eyes_[s];
    if (pe.squaredNorm() > 9.0f) continue;
    // Inside the opening the skin sinks just behind the eyeball's surface, which then shows.
    const float cut = std::max({fissure(q, s == 0 ? 1 : -1), -pe.z(),
                                static_cast<float>(p_.eye_radius) - 0.05f - pe.norm()});
    skin = smax(skin, -cut, 0.1f);
  }
  return skin;
}

}  // namespace lasyn
