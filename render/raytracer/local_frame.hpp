#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace lasyn {

// An orthonormal shading frame around a unit normal: local z is the normal, so a direction's
// local z is the cosine of its angle to the normal. Built branch-free (Duff et al. 2017,
// "Building an orthonormal basis, revisited") so that it is continuous except at n = -z.
struct LocalFrame {
  Eigen::Vector3f s, t, n;

  explicit LocalFrame(const Eigen::Vector3f& normal) : n(normal) {
    const float sign = std::copysign(1.0f, n.z());
    const float a = -1.0f / (sign + n.z());
    const float b = n.x() * n.y() * a;
    s = Eigen::Vector3f(1.0f + sign * n.x() * n.x() * a, sign * b, -sign * n.x());
    t = Eigen::Vector3f(b, sign + n.y() * n.y() * a, -n.y());
  }

  Eigen::Vector3f to_local(const Eigen::Vector3f& v) const {
    return {v.dot(s), v.dot(t), v.dot(n)};
  }
  Eigen::Vector3f to_world(const Eigen::Vector3f& v) const {
    return v.x() * s + v.y() * t + v.z() * n;
  }
};

// A cosine-weighted direction on the local upper hemisphere from u in [0, 1)^2 (pdf cos/pi):
// a uniform point on the unit disc lifted to the hemisphere.
inline Eigen::Vector3f sample_cosine_hemisphere(const Eigen::Vector2f& u) {
  const float r = std::sqrt(u.x());
  const float phi = 2.0f * std::numbers::pi_v<float> * u.y();
  return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::max(0.0f, 1.0f - u.x()))};
}

}  // namespace lasyn
