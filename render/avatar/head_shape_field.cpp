#include "avatar/head_shape_field.hpp"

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
    largest_residual_ = std::max(largest_residual_, static_cast<float>(std::abs(residual[i])));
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
  }
  return smin(head, body(q), 3.5f);
}

float HeadShapeField::face(const V& q) const {
  const V m = mirrored(q);
  const float w = static_cast<float>(p_.head_width), l = static_cast<float>(p_.head_length);
  const float crown = static_cast<float>(p_.crown_height);
  const float cranium = ellipsoid(q, V(0, 3.2f, -0.4f), V(0.5f * w, crown - 3.2f, 0.5f * l));
  const float scalp = smin(cranium, ellipsoid(q, V(0, 6.6f, 3.2f), V(7.0f, 5.8f, 7.0f)), 3.0f);
  float d = smin(scalp, ellipsoid(q, V(0, -5.8f, 4.6f), V(5.3f, 4.1f, 5.4f)), 2.5f);
  const float cb = 0.8f + 0.2f * static_cast<float>(p_.cheekbone);
  d = smin(d, ellipsoid(m, V(3.0f, 1.2f, 7.6f), V(1.8f, 1.1f, 1.8f)), 1.2f);
  d = smin(d, ellipsoid(m, V(4.5f, 1.2f, 6.9f), cb * V(1.7f, 1.2f, 1.65f)), 1.2f);
  d = smin(d, ellipsoid(m, V(3.3f, -2.4f, 7.0f), V(2.2f, 2.4f, 2.1f)), 1.5f);
  const float b = static_cast<float>(p_.brow_ridge);
  const float brow =
      std::min(cone(m, V(0.9f, 5.05f, 9.35f), V(3.6f, 5.35f, 8.75f), 0.62f * b, 0.6f * b),
               cone(m, V(3.6f, 5.35f, 8.75f), V(5.5f, 4.7f, 6.9f), 0.6f * b, 0.5f * b));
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
  d = smin(d, ellipsoid(m, V(1.05f, -1.35f, 10.85f), V(0.65f, 0.62f, 0.8f)), 0.5f);
  d = smin(d, ellipsoid(q, V(0, -1.7f, 11.0f), V(0.9f, 0.6f, 1.2f)), 0.4f);
  return smax(d, -ellipsoid(m, V(0.55f, -2.05f, 11.45f), V(0.3f, 0.22f, 0.45f)), 0.15f);
}

float HeadShapeField::lip(const V& q, bool upper) const {
  const float half = kMouthHalfWidth + 0.25f;
  const float u = std::clamp(q.x() / half, -1.0f, 1.0f);
  const float outside = std::abs(q.x()) - half;
  const float f = std::max(std::sqrt(1 - u * u), 0.15f);
  const float full = static_cast<float>(p_.lip_fullness);
  const float ry = (upper ? 0.72f : 0.75f) * full * std::pow(f, 0.6f) + 0.05f;
  const float rz = (upper ? 0.85f : 0.8f) * full * std::sqrt(f) + 0.05f;
  const float yc = upper ? lip_line_y(u * half) + 0.66f * ry : lip_line_y(u * half) - 0.98f * ry;
  const float x = u * half;
  const float zc = (upper ? 10.5f : 10.25f) - 0.13f * x * x;
  return std::max(ellipse_yz(q.y() - yc, q.z() - zc, ry, rz), outside);
}

float HeadShapeField::mouth_and_jaw(const V& q) const {
  const V m = mirrored(q);
  float d = ellipsoid(q, V(0, -4.6f, 7.6f), V(3.6f, 2.9f, 3.4f));
  d = smin(d, ellipsoid(q, V(0, -2.8f, 8.3f), V(3.2f, 1.5f, 2.2f)), 1.0f);
  d = smin(d, std::min(lip(q, true), lip(q, false)), 0.35f);
  const float chin = static_cast<float>(p_.chin_size);
  d = smin(d, ellipsoid(q, V(0, -9.8f, 8.6f), chin * V(2.2f, 1.45f, 1.3f)), 1.0f);
  const V gonion(0.5f * static_cast<float>(p_.jaw_width), -7.3f, 0.3f);
  d = smin(d, cone(m, gonion, V(2.4f, -10.2f, 7.6f), 1.2f, 1.3f), 1.5f);
  return smin(d, cone(m, gonion, V(gonion.x() - 0.2f, -1.5f, -0.3f), 1.2f, 1.0f), 1.5f);
}

float HeadShapeField::ears(const V& q) const {
  const V m = mirrored(q);
  const float len = static_cast<float>(p_.ear_length);
  const V pe = m - V(7.35f, 0.5f, -0.9f);
  // Turned so the rim stands off the head behind, and tilted back at the top.
  const float yaw = 0.35f, pitch = 0.26f;
  const float x1 = std::cos(yaw) * pe.x() + std::sin(yaw) * pe.z();
  const float z1 = -std::sin(yaw) * pe.x() + std::cos(yaw) * pe.z();
  const float y2 = std::cos(pitch) * pe.y() + std::sin(pitch) * z1;
  const float z2 = -std::sin(pitch) * pe.y() + std::cos(pitch) * z1;
  const V local(x1, y2, z2);
  const float ear = ellipsoid(local, V::Zero(), V(0.5f, 0.5f * len, 0.3f * len));
  const float concha =
      ellipsoid(local, V(0.45f, -0.05f * len, 0.04f * len), V(0.4f, 0.3f * len, 0.2f * len));
  return smax(ear, -concha, 0.25f);
}

float HeadShapeField::body(const V& q) const {
  const float r = static_cast<float>(p_.neck_radius);
  const float s = static_cast<float>(p_.shoulder_width);
  const V n(q.x() * 0.95f, q.y(), q.z() * 1.05f);
  const float neck = cone(n, V(0, -2.0f, -1.2f), V(0, -24.0f, -1.0f), r, r);
  const V m = mirrored(q);
  float torso = cone(m, V(2.0f, -19.5f, -1.6f), V(0.5f * s - 4.5f, -24.0f, -1.8f), 5.2f, 4.6f);
  torso =
      smin(torso, round_box(q, V(0, -30.5f, -1.2f), V(0.5f * s - 8.0f, 6.5f, 4.8f), 4.0f), 3.0f);
  torso = smax(torso, -(q.y() + 33.0f), 1.0f);
  return smin(neck, torso, 5.0f);
}

float HeadShapeField::above_hairline(const V& q) const {
  // y = a + b cos(phi) + c cos(2 phi) through the forehead (phi = 0), above the ears
  // (phi = 90 degrees) and the nape (phi = 180 degrees).
  const float front = static_cast<float>(p_.hairline_height), side = 5.2f, back = -2.5f;
  const float b = 0.5f * (front - back);
  const float a = 0.5f * (0.5f * (front + back) + side);
  const float c = 0.5f * (front + back) - a;
  const float phi = std::atan2(q.x(), q.z() - 1.0f);
  return q.y() - (a + b * std::cos(phi) + c * std::cos(2 * phi));
}

float HeadShapeField::hair(const V& q, float scalp) const {
  return smax(scalp - static_cast<float>(p_.hair_thickness), -above_hairline(q), 0.8f);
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
