#include "render/avatar/head_eyelids.hpp"

#include <algorithm>
#include <cmath>

#include "render/avatar/smoothstep.hpp"

namespace lasyn {
namespace {
// The lid's turn at elevation theta in the slice at lateral offset x.
float lid_turn(const HeadParameters& p, float lateral, float radius, float theta) {
  const auto [upper, lower] = lid_margins(p, lateral);
  const float shell = static_cast<float>(p.eye_radius) + 0.22f;
  auto elevation = [&](float y) {
    return std::atan2(y, std::sqrt(std::max(shell * shell - lateral * lateral - y * y, 0.01f)));
  };
  const float tu = elevation(upper), tl = elevation(lower);
  const float tm = tl + 0.25f * (tu - tl), tc = 0.5f * (tu + tl);
  const float reach = smoothstep(static_cast<float>(p.eye_radius) + 1.3f,
                                 static_cast<float>(p.eye_radius) + 0.9f, radius);
  // The lids overshoot the meeting line a little so that no slit stays open between them.
  const float overlap = 0.07f;
  if (theta >= tc) return (tu - tm + overlap) * smoothstep(tu + 1.1f, tu, theta) * reach;
  return -(tm - tl + overlap) * smoothstep(tl - 0.6f, tl, theta) * reach;
}

}  // namespace

std::vector<Eigen::Vector3f> closed_eyelid_pose(const AvatarMesh& mesh, std::size_t skin_vertices,
                                                const HeadParameters& p, int side) {
  std::vector<Eigen::Vector3f> pose = mesh.positions;
  const Eigen::Vector3f centre = eye_centre(p, side);
  const float half = eye_fissure_half_width(p);
  const float eye_r = static_cast<float>(p.eye_radius);
  for (std::size_t v = 0; v < skin_vertices; ++v) {
    if (mesh.parts[v] != RigPart::Face) continue;
    const Eigen::Vector3f d = mesh.positions[v] - centre;
    const float radius = d.norm();
    if (radius > static_cast<float>(p.eye_radius) + 1.3f || d.z() < -0.3f) continue;
    const float lateral = side * d.x();
    if (std::abs(lateral) > half) continue;
    const float theta = std::atan2(d.y(), d.z());
    const float turn = lid_turn(p, lateral, radius, theta);
    if (turn == 0) continue;
    const float turned = theta - turn;
    const float r_yz = std::hypot(d.y(), d.z());
    Eigen::Vector3f moved(d.x(), r_yz * std::sin(turned), r_yz * std::cos(turned));
    // The lid margins lie inside the corneal bulge's radius; lifted off it when they cover it.
    if (radius > eye_r) moved *= std::max(radius, eye_r + kCorneaBulge + 0.04f) / radius;
    pose[v] = centre + moved;
  }
  return pose;
}

}  // namespace lasyn
