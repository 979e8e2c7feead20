#include "render/avatar/procedural_head.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <queue>
#include <set>

#include "core/error.hpp"
#include "render/avatar/head_parameters.hpp"
#include "render/avatar/head_shape_field.hpp"

namespace lasyn {
namespace {

using V = Eigen::Vector3f;

class ProceduralHead : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { head_ = new AvatarMesh(build_procedural_head({}, 11, "scene")); }
  static void TearDownTestSuite() { delete head_; }
  static const AvatarMesh& head() { return *head_; }
  static AvatarMesh* head_;
};
AvatarMesh* ProceduralHead::head_ = nullptr;

bool is_skin(Material m) {
  return m == Material::Skin || m == Material::Lips || m == Material::Hair ||
         m == Material::MouthCavity || m == Material::Cloth;
}

std::vector<Eigen::Vector3i> triangles_where(const AvatarMesh& mesh, bool (*keep)(Material)) {
  std::vector<Eigen::Vector3i> out;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    if (keep(mesh.materials[t])) out.push_back(mesh.triangles[t]);
  }
  return out;
}

double volume(const std::vector<V>& positions, const std::vector<Eigen::Vector3i>& tris) {
  double v = 0;
  for (const auto& t : tris) {
    v += positions[t[0]].cast<double>().dot(
             positions[t[1]].cast<double>().cross(positions[t[2]].cast<double>())) /
         6;
  }
  return v;
}

// Number of directed edges that are not matched by exactly one opposite edge.
int open_edges(const std::vector<Eigen::Vector3i>& tris) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : tris) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  int bad = 0;
  for (const auto& [e, n] : directed) {
    const auto back = directed.find({e.second, e.first});
    if (n != 1 || back == directed.end() || back->second != 1) ++bad;
  }
  return bad;
}

// The material of the first triangle a ray hits (brute-force Moeller-Trumbore).
std::optional<Material> first_hit(const AvatarMesh& mesh, const std::vector<V>& positions,
                                  const V& origin, const V& dir) {
  float nearest = 1e30f;
  std::optional<Material> hit;
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const V a = positions[mesh.triangles[t][0]], b = positions[mesh.triangles[t][1]],
            c = positions[mesh.triangles[t][2]];
    const V e1 = b - a, e2 = c - a, pv = dir.cross(e2);
    const float det = e1.dot(pv);
    if (std::abs(det) < 1e-12f) continue;
    const V tv = origin - a;
    const float u = tv.dot(pv) / det;
    if (u < 0 || u > 1) continue;
    const V qv = tv.cross(e1);
    const float v = dir.dot(qv) / det, dist = e2.dot(qv) / det;
    if (v < 0 || u + v > 1 || dist <= 0 || dist >= nearest) continue;
    nearest = dist;
    hit = mesh.materials[t];
  }
  return hit;
}

TEST_F(ProceduralHead, IsAValidMeshOfTheRightSize) {
  EXPECT_NO_THROW(validate_avatar_mesh(head(), "scene"));
  EXPECT_GE(head().triangle_count(), 40000u);
  EXPECT_LE(head().triangle_count(), 150000u);
  std::set<Material> materials(head().materials.begin(), head().materials.end());
  EXPECT_EQ(materials.size(), static_cast<std::size_t>(kMaterialCount));
  std::set<RigPart> parts(head().parts.begin(), head().parts.end());
  EXPECT_EQ(parts.size(), 6u);
  for (float w : head().head_weight) ASSERT_TRUE(w >= 0 && w <= 1);
  for (const V& a : head().albedo) ASSERT_TRUE((a.array() >= 0).all() && (a.array() <= 1).all());
}

TEST_F(ProceduralHead, SkinIsWatertightAndEnclosesAHeadAndShoulders) {
  const auto skin = triangles_where(head(), is_skin);
  EXPECT_EQ(open_edges(skin), 0);
  // Head about 4 l, neck and the shoulders' block about 11 l.
  const double litres = volume(head().positions, skin) / 1000;
  EXPECT_GT(litres, 9.0);
  EXPECT_LT(litres, 22.0);
  std::size_t tiny = 0;
  for (const auto& t : skin) {
    const V& a = head().positions[t[0]];
    if ((head().positions[t[1]] - a).cross(head().positions[t[2]] - a).norm() < 1e-7f) ++tiny;
  }
  EXPECT_EQ(tiny, 0u);
}

TEST_F(ProceduralHead, EyeballsAreClosedSpheresLookingForward) {
  const auto eyes = triangles_where(head(), [](Material m) { return m == Material::Eye; });
  EXPECT_EQ(open_edges(eyes), 0);
  const double r = procedural_head_defaults().at("eye_radius");
  const double sphere = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  EXPECT_NEAR(volume(head().positions, eyes), 2 * sphere, 0.06 * 2 * sphere);
  // The pupil's vertices (the darkest) lie around +z from the eye's centre.
  for (int side : {1, -1}) {
    const RigPart part = side > 0 ? RigPart::EyeLeft : RigPart::EyeRight;
    const V centre = eye_centre(make_head_parameters({}, "scene"), side);
    V pupil = V::Zero();
    for (std::size_t v = 0; v < head().vertex_count(); ++v) {
      if (head().parts[v] == part && head().albedo[v].maxCoeff() < 0.02f) {
        pupil += (head().positions[v] - centre).normalized();
      }
    }
    EXPECT_GT(pupil.normalized().z(), 0.999f);
  }
  const auto teeth = triangles_where(head(), [](Material m) { return m == Material::Teeth; });
  EXPECT_EQ(open_edges(teeth), 0);
  EXPECT_GT(volume(head().positions, teeth), 0.0);
}

TEST_F(ProceduralHead, MarkersSitOnTheSkinAtTheTemplate) {
  for (int m = 0; m < kMarkerCount; ++m) {
    const MarkerInfo& info = marker_set()[m];
    const V target(info.x, info.y, info.z);
    EXPECT_LT((head().marker_position(m) - target).norm(), 0.3f) << info.name;
    EXPECT_NE(head().parts[head().marker_vertices[m]], RigPart::Body) << info.name;
  }
  // The field itself passes through the template, before any vertex is nudged.
  const HeadShapeField field(make_head_parameters({}, "scene"));
  for (const MarkerInfo& info : marker_set()) {
    EXPECT_NEAR(field(V(info.x, info.y, info.z)), 0.0f, 0.02f) << info.name;
  }
  const V upper = head().marker_position(*marker_index("UPPER_LIP_C"));
  const V lower = head().marker_position(*marker_index("LOWER_LIP_C"));
  EXPECT_NEAR(upper.y() - lower.y(), 2.4f, 1e-4f);
}

// The mandible carries the lower lip and the chin; the corners, the upper lip and the jaw's
// angles are the markers' (face_rig.hpp), and the lips' rigid neighbours take no share.
TEST_F(ProceduralHead, TheJawOwnsTheLowerLipAndTheChinOnly) {
  ASSERT_EQ(head().jaw_share.size(), head().vertex_count());
  const auto share = [&](const char* name) {
    return head().jaw_share[head().marker_vertices[*marker_index(name)]];
  };
  for (const char* name : {"LOWER_LIP_C", "LOWER_LIP_L", "LOWER_LIP_R", "CHIN_L", "CHIN_R"}) {
    EXPECT_FLOAT_EQ(share(name), 1.0f) << name;
  }
  EXPECT_GT(share("CHIN_C"), 0.85f);  // where the share starts to fade down the throat
  for (const char* name : {"MOUTH_CORNER_L", "MOUTH_CORNER_R", "UPPER_LIP_C", "UPPER_LIP_L",
                           "JAW_L", "CHEEK_L", "NASOLABIAL_L"}) {
    EXPECT_FLOAT_EQ(share(name), 0.0f) << name;
  }
  for (std::size_t v = 0; v < head().vertex_count(); ++v) {
    if (head().parts[v] != RigPart::Face) {
      ASSERT_EQ(head().jaw_share[v], 0.0f) << v;
    }
  }
}

TEST_F(ProceduralHead, UpperAndLowerLipsAreSeparateSurfaces) {
  std::vector<std::vector<int>> neighbours(head().vertex_count());
  for (std::size_t t = 0; t < head().triangle_count(); ++t) {
    if (!is_skin(head().materials[t])) continue;
    for (int k = 0; k < 3; ++k) {
      neighbours[head().triangles[t][k]].push_back(head().triangles[t][(k + 1) % 3]);
    }
  }
  // Search the skin near the front of the mouth only: through the corners or the cavity the
  // two lips are of course one surface.
  const V mouth(0, -5.6f, 10.6f);
  auto reached = [&](int from) {
    std::vector<bool> seen(head().vertex_count(), false);
    std::queue<int> queue;
    queue.push(from);
    seen[from] = true;
    while (!queue.empty()) {
      const int v = queue.front();
      queue.pop();
      for (int n : neighbours[v]) {
        const V& q = head().positions[n];
        if (seen[n] || (q - mouth).norm() > 2.0f || q.z() < 9.6f) continue;
        seen[n] = true;
        queue.push(n);
      }
    }
    return seen;
  };
  const auto seen = reached(head().marker_vertices[*marker_index("UPPER_LIP_C")]);
  EXPECT_TRUE(seen[head().marker_vertices[*marker_index("UPPER_LIP_L")]]);
  EXPECT_FALSE(seen[head().marker_vertices[*marker_index("LOWER_LIP_C")]]);
  EXPECT_FALSE(seen[head().marker_vertices[*marker_index("LOWER_LIP_R")]]);
}

TEST_F(ProceduralHead, TeethHideBehindTheLipsAtRestAndOverlapWithAnOverbite) {
  float upper_edge = 1e9f, lower_edge = -1e9f, upper_front = -1e9f, lower_front = -1e9f;
  float tongue_tip = -1e9f, tongue_front_top = -1e9f, tongue_top = -1e9f;
  for (std::size_t t = 0; t < head().triangle_count(); ++t) {
    for (int k = 0; k < 3; ++k) {
      const int v = head().triangles[t][k];
      const V& q = head().positions[v];
      if (head().materials[t] == Material::Tongue) {
        EXPECT_EQ(head().parts[v], RigPart::Jaw);
        tongue_tip = std::max(tongue_tip, q.z());
        tongue_top = std::max(tongue_top, q.y());
        if (q.z() > 6.5f) tongue_front_top = std::max(tongue_front_top, q.y());
      }
      if (head().materials[t] != Material::Teeth || std::abs(q.x()) > 0.5f) continue;
      if (head().parts[v] == RigPart::Skull) {
        upper_edge = std::min(upper_edge, q.y());
        upper_front = std::max(upper_front, q.z());
      } else {
        lower_edge = std::max(lower_edge, q.y());
        lower_front = std::max(lower_front, q.z());
      }
    }
  }
  // Upper incisors 2 mm below the stomion, lower ones 2.5 mm higher and behind them.
  EXPECT_NEAR(upper_edge, lip_line_y(0) - 0.2f, 0.02f);
  EXPECT_NEAR(lower_edge - upper_edge, 0.25f, 0.03f);
  EXPECT_NEAR(upper_front - lower_front, 0.6f, 0.03f);
  // The tongue's tip 1.2 cm behind the lower incisors' labial face, below their edge as far
  // back as the premolars; its back rises 6 mm above it toward the palate (jaw_motion_test checks
  // that it clears the teeth, gums and cavity wall, and shows when the jaw opens).
  EXPECT_NEAR(lower_front - tongue_tip, 1.2f, 0.02f);
  EXPECT_LT(tongue_front_top, lower_edge - 0.1f);
  EXPECT_NEAR(tongue_top - lower_edge, 0.6f, 0.05f);
  // Seen from the front at rest: lip above and below the slit, the incisors through it.
  const V back(0, 0, -1);
  EXPECT_EQ(first_hit(head(), head().positions, V(0, lip_line_y(0) + 0.2f, 20), back),
            Material::Lips);
  EXPECT_EQ(first_hit(head(), head().positions, V(0, lip_line_y(0) - 0.25f, 20), back),
            Material::Lips);
  EXPECT_EQ(first_hit(head(), head().positions, V(0, lip_line_y(0), 20), back), Material::Teeth);
}

TEST_F(ProceduralHead, BlinkClosesEachEyeOnly) {
  const HeadParameters p = make_head_parameters({}, "scene");
  const V left = eye_centre(p, 1), right = eye_centre(p, -1);
  const V back(0, 0, -1);
  auto at = [&](const V& c) { return V(c.x(), c.y(), 20.0f); };
  EXPECT_EQ(first_hit(head(), head().positions, at(left), back), Material::Eye);
  EXPECT_EQ(first_hit(head(), head().positions, at(right), back), Material::Eye);
  const auto closed_left = first_hit(head(), head().blink_left, at(left), back);
  ASSERT_TRUE(closed_left.has_value());
  EXPECT_TRUE(is_skin(*closed_left) && *closed_left != Material::MouthCavity);
  EXPECT_EQ(first_hit(head(), head().blink_left, at(right), back), Material::Eye);
  EXPECT_TRUE(is_skin(*first_hit(head(), head().blink_right, at(right), back)));
  // The lids slide over the eyeball, never into it or the cornea.
  const float r = static_cast<float>(p.eye_radius);
  int moved = 0;
  for (std::size_t v = 0; v < head().vertex_count(); ++v) {
    if (head().blink_left[v] == head().positions[v]) continue;
    ++moved;
    ASSERT_EQ(head().parts[v], RigPart::Face);
    const float before = (head().positions[v] - left).norm();
    const float after = (head().blink_left[v] - left).norm();
    ASSERT_GE(after, before - 1e-4f);
    if (before > r) {
      ASSERT_GT(after, r + kCorneaBulge);
    }
  }
  EXPECT_GT(moved, 100);
}

TEST_F(ProceduralHead, IsDeterministicAndSeedOnlyChangesAlbedo) {
  const AvatarMesh again = build_procedural_head({}, 11, "scene");
  ASSERT_EQ(again.vertex_count(), head().vertex_count());
  EXPECT_TRUE(again.positions == head().positions);
  EXPECT_TRUE(again.albedo == head().albedo);
  EXPECT_TRUE(again.triangles == head().triangles);
  const AvatarMesh other = build_procedural_head({{"grid_spacing", 0.5}}, 12, "scene");
  EXPECT_LT(other.triangle_count(), head().triangle_count() / 2);
  EXPECT_FALSE(other.albedo[0] == head().albedo[0] && other.albedo[1] == head().albedo[1]);
}

TEST(ProceduralHeadParameters, RefusesUnknownAndOutOfRangeNames) {
  try {
    build_procedural_head({{"nose_lenght", 3.0}}, 1, "scenes/a.json");
    FAIL() << "accepted an unknown parameter";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scenes/a.json"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("/avatar/parameters/nose_lenght"), std::string::npos);
  }
  EXPECT_THROW(build_procedural_head({{"eye_radius", 3.0}}, 1, "s"), Error);
  EXPECT_THROW(build_procedural_head({{"skin_tone", std::nan("")}}, 1, "s"), Error);
  EXPECT_EQ(procedural_head_defaults().size(), head_parameter_table().size());
  EXPECT_DOUBLE_EQ(procedural_head_defaults().at("eye_radius"), 1.2);
}

}  // namespace
}  // namespace lasyn
