#include "render/rig/jaw_motion.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "face/marker_set.hpp"
#include "render/avatar/procedural_head.hpp"
#include "render/rig/face_rig.hpp"
#include "tests/support/jaw_drop.hpp"

namespace lasyn {
namespace {

using V = Eigen::Vector3f;

// The jaw opened through the rig as render_test opens it (tests/support/jaw_drop.hpp): 1.5 cm.
RigFrame jaw_open_frame() {
  RigFrame frame;
  frame.marker_offsets = testing_support::jaw_drop_offsets(1.5);
  return frame;
}

// The default head, its rig and the pose of a 1.5 cm jaw opening, built once.
class OpenJaw : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    head_ = new AvatarMesh(build_procedural_head({}, 1, "scene"));
    rig_ = new FaceRig(*head_);
    open_ = new std::vector<V>();
    rig_->deform(jaw_open_frame(), *open_);
  }
  static void TearDownTestSuite() {
    delete open_;
    delete rig_;
    delete head_;
  }
  static const AvatarMesh& head() { return *head_; }
  static const std::vector<V>& open() { return *open_; }
  static AvatarMesh* head_;
  static FaceRig* rig_;
  static std::vector<V>* open_;
};
AvatarMesh* OpenJaw::head_ = nullptr;
FaceRig* OpenJaw::rig_ = nullptr;
std::vector<V>* OpenJaw::open_ = nullptr;

bool vertex_of(const AvatarMesh& mesh, std::size_t t, Material material) {
  return mesh.materials[t] == material;
}

std::vector<int> vertices_of(const AvatarMesh& mesh, Material material) {
  std::vector<bool> seen(mesh.vertex_count(), false);
  std::vector<int> out;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (!vertex_of(mesh, t, material)) continue;
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[t][k];
      if (!seen[v]) out.push_back(v);
      seen[v] = true;
    }
  }
  return out;
}

// Moeller-Trumbore: the distance along the ray to triangle t, if it is hit ahead.
std::optional<float> hit_distance(const AvatarMesh& mesh, const std::vector<V>& positions,
                                  std::size_t t, const V& origin, const V& dir) {
  const V a = positions[mesh.triangles[t][0]], b = positions[mesh.triangles[t][1]],
          c = positions[mesh.triangles[t][2]];
  const V e1 = b - a, e2 = c - a, pv = dir.cross(e2);
  const float det = e1.dot(pv);
  if (std::abs(det) < 1e-12f) return std::nullopt;
  const V tv = origin - a;
  const float u = tv.dot(pv) / det;
  if (u < 0 || u > 1) return std::nullopt;
  const V qv = tv.cross(e1);
  const float v = dir.dot(qv) / det, dist = e2.dot(qv) / det;
  if (v < 0 || u + v > 1 || dist <= 0) return std::nullopt;
  return dist;
}

// The triangles of one kind of closed surface in one pose, with their bounding boxes.
struct Surfaces {
  std::vector<std::size_t> triangles;
  std::vector<Eigen::AlignedBox3f> boxes;
};

template <typename Keep>
Surfaces surfaces(const AvatarMesh& mesh, const std::vector<V>& positions, Keep keep) {
  Surfaces out;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (!keep(mesh.materials[t])) continue;
    Eigen::AlignedBox3f box;
    for (int k = 0; k < 3; ++k) box.extend(positions[mesh.triangles[t][k]]);
    out.triangles.push_back(t);
    out.boxes.push_back(box);
  }
  return out;
}

// Whether p lies inside the closed surfaces: an odd number of crossings along a ray toward +x
// (skewed off the grid's axes, so that it meets no edge exactly). A triangle can be crossed
// only where its box's x range, beyond p, takes the ray into its box's y and z ranges.
bool inside(const AvatarMesh& mesh, const std::vector<V>& positions, const Surfaces& surfaces,
            const V& p) {
  const V slope(1.0f, 0.0123f, 0.0271f);
  const V dir = slope.normalized();
  int crossings = 0;
  for (std::size_t i = 0; i < surfaces.triangles.size(); ++i) {
    const Eigen::AlignedBox3f& box = surfaces.boxes[i];
    if (box.max().x() < p.x()) continue;
    const float from = std::max(p.x(), box.min().x()) - p.x(), to = box.max().x() - p.x();
    if (p.y() + to * slope.y() < box.min().y() || p.y() + from * slope.y() > box.max().y() ||
        p.z() + to * slope.z() < box.min().z() || p.z() + from * slope.z() > box.max().z()) {
      continue;
    }
    if (hit_distance(mesh, positions, surfaces.triangles[i], p, dir)) ++crossings;
  }
  return crossings % 2 == 1;
}

std::optional<Material> first_hit(const AvatarMesh& mesh, const std::vector<V>& positions,
                                  const V& origin, const V& dir) {
  float nearest = 1e30f;
  std::optional<Material> hit;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const std::optional<float> d = hit_distance(mesh, positions, t, origin, dir);
    if (d && *d < nearest) nearest = *d, hit = mesh.materials[t];
  }
  return hit;
}

bool is_skin(Material m) {
  return m == Material::Skin || m == Material::Lips || m == Material::Hair ||
         m == Material::MouthCavity || m == Material::Cloth;
}

TEST_F(OpenJaw, TheTongueRidesWithTheJaw) {
  const Eigen::Isometry3f jaw = jaw_motion(head(), jaw_open_frame().marker_offsets).cast<float>();
  float drop = 0;
  const std::vector<int> tongue = vertices_of(head(), Material::Tongue);
  ASSERT_GT(tongue.size(), 100u);
  for (const int v : tongue) {
    ASSERT_EQ(head().parts[v], RigPart::Jaw);
    ASSERT_LT((open()[v] - jaw * head().positions[v]).norm(), 1e-4f);
    drop += head().positions[v].y() - open()[v].y();
  }
  EXPECT_GT(drop / tongue.size(), 1.0f);
}

// No tongue vertex lies inside the flesh (the skin's closed surface, whose outside includes
// the mouth cavity), a tooth or the gums in this pose.
void expect_tongue_clear(const AvatarMesh& head, const std::vector<V>& positions) {
  const Surfaces flesh = surfaces(head, positions, is_skin);
  const Surfaces teeth = surfaces(head, positions, [](Material m) { return m == Material::Teeth; });
  const Surfaces gums = surfaces(head, positions, [](Material m) { return m == Material::Gums; });
  for (const int v : vertices_of(head, Material::Tongue)) {
    const V& p = positions[v];
    ASSERT_FALSE(inside(head, positions, flesh, p)) << "in the flesh at " << p.transpose();
    ASSERT_FALSE(inside(head, positions, teeth, p)) << "in a tooth at " << p.transpose();
    ASSERT_FALSE(inside(head, positions, gums, p)) << "in the gums at " << p.transpose();
  }
}

TEST_F(OpenJaw, TheTongueStaysInTheMouthBehindTheLowerIncisors) {
  expect_tongue_clear(head(), head().positions);
  expect_tongue_clear(head(), open());
  float lingual = 1e9f, tip = -1e9f, top = -1e9f, lower_edge = -1e9f;
  for (const int v : vertices_of(head(), Material::Teeth)) {
    if (head().parts[v] != RigPart::Jaw || std::abs(open()[v].x()) > 0.6f) continue;
    lingual = std::min(lingual, open()[v].z());
    lower_edge = std::max(lower_edge, open()[v].y());
  }
  for (const int v : vertices_of(head(), Material::Tongue)) {
    const V& p = open()[v];
    if (std::abs(p.x()) < 0.6f) tip = std::max(tip, p.z());
    top = std::max(top, p.y());
  }
  // Measured: the tip 0.25 cm behind the incisors, the top 0.9 cm above their edge.
  EXPECT_LT(tip, lingual - 0.15f);
  EXPECT_GT(top, lower_edge + 0.6f);
}

TEST_F(OpenJaw, TheOpenMouthShowsTheTongue) {
  // Rays from the default camera through the opening between the lips.
  const V camera(0, -3, 78);
  int tongue = 0, rays = 0;
  for (float x = -1.5f; x <= 1.5f; x += 0.25f) {
    for (float y = -7.5f; y <= -5.0f; y += 0.125f) {
      const V target(x, y, 9.0f);
      const std::optional<Material> hit =
          first_hit(head(), open(), camera, (target - camera).normalized());
      ++rays;
      tongue += hit == Material::Tongue;
    }
  }
  // Measured 60 of 273; 22 while the lower lip followed the jaw only part way and hid
  // everything below 6.35 cm under the midline.
  std::printf("[ figures  ] %d of %d rays through the opening meet the tongue first\n", tongue,
              rays);
  EXPECT_GT(tongue, rays / 20);
}

}  // namespace
}  // namespace lasyn
