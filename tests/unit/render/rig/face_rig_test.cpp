#include "render/rig/face_rig.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

constexpr float kStep = 0.5f;

// A flat face sheet in the plane z = 10 (x in [-7, 7], y in [-11, 10], 0.5 cm grid) with a
// mouth slit: the cells between y = -6 and y = -5.5 for |x| <= 2 are missing, so the upper
// lip (y >= -5.5) and the lower lip (y <= -6) meet only at the corners. Markers bind to the
// grid vertices nearest their template positions. Behind it, four rigid probes: a skull
// triangle, a jaw triangle, a left-eye triangle and a body triangle with head weights 0 and 0.5.
struct TestFace {
  AvatarMesh mesh;
  int nx = 29, ny = 43;
  int vertex(float x, float y) const {
    return static_cast<int>(std::lround((y + 11) / kStep)) * nx +
           static_cast<int>(std::lround((x + 7) / kStep));
  }
  int skull = 0, jaw = 0, eye = 0, body = 0;
};

TestFace test_face() {
  TestFace f;
  AvatarMesh& m = f.mesh;
  for (int j = 0; j < f.ny; ++j) {
    for (int i = 0; i < f.nx; ++i) m.positions.emplace_back(-7 + kStep * i, -11 + kStep * j, 10);
  }
  for (int j = 0; j + 1 < f.ny; ++j) {
    for (int i = 0; i + 1 < f.nx; ++i) {
      const float x = -7 + kStep * (i + 0.5f), y = -11 + kStep * (j + 0.5f);
      if (std::abs(x) <= 2 && y > -6 && y < -5.5) continue;  // the mouth
      const int a = j * f.nx + i;
      m.triangles.emplace_back(a, a + 1, a + 1 + f.nx);
      m.triangles.emplace_back(a, a + 1 + f.nx, a + f.nx);
    }
  }
  m.parts.assign(m.positions.size(), RigPart::Face);
  const auto probe = [&](RigPart part, Eigen::Vector3f at) {
    const int first = static_cast<int>(m.positions.size());
    for (const Eigen::Vector3f& d :
         {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0)}) {
      m.positions.push_back(at + d);
      m.parts.push_back(part);
    }
    m.triangles.emplace_back(first, first + 1, first + 2);
    return first;
  };
  f.skull = probe(RigPart::Skull, {0, 5, 0});
  f.jaw = probe(RigPart::Jaw, {0, -8, 6});
  f.eye = probe(RigPart::EyeLeft, {3, 3, 7});
  f.body = probe(RigPart::Body, {0, -20, 0});
  m.albedo.assign(m.positions.size(), Eigen::Vector3f::Constant(0.5f));
  m.materials.assign(m.triangles.size(), Material::Skin);
  m.head_weight.assign(m.positions.size(), 1.0f);
  m.head_weight[f.body] = 0.0f;
  m.head_weight[f.body + 1] = 0.5f;
  m.head_weight[f.body + 2] = 0.0f;
  for (int k = 0; k < kMarkerCount; ++k) {
    const MarkerInfo& info = marker_set()[k];
    m.marker_vertices[k] = f.vertex(static_cast<float>(info.x), static_cast<float>(info.y));
  }
  m.jaw_pivot = {0, -1, 1};
  return f;
}

RigFrame rest() {
  RigFrame frame;
  frame.marker_offsets = Eigen::Matrix3Xd::Zero(3, kMarkerCount);
  return frame;
}

TEST(FaceRig, InterpolatesTheMarkersExactly) {
  const TestFace f = test_face();
  const FaceRig rig(f.mesh);
  RigFrame frame = rest();
  Rng rng(7);
  for (Eigen::Index i = 0; i < frame.marker_offsets.size(); ++i) {
    frame.marker_offsets.data()[i] = rng.normal(0, 0.3);
  }
  std::vector<Eigen::Vector3f> positions;
  rig.deform(frame, positions);
  ASSERT_EQ(positions.size(), f.mesh.vertex_count());
  for (int m = 0; m < kMarkerCount; ++m) {
    const int v = f.mesh.marker_vertices[m];
    const Eigen::Vector3f moved = positions[v] - f.mesh.positions[v];
    EXPECT_LT((moved - frame.marker_offsets.col(m).cast<float>()).norm(), 1e-4f)
        << marker_set()[m].name;
  }
  std::vector<Eigen::Vector3f> again;
  rig.deform(frame, again);
  EXPECT_EQ(positions, again);
}

TEST(FaceRig, UpperLipMarkerLeavesTheLowerLip) {
  const TestFace f = test_face();
  const FaceRig rig(f.mesh);
  RigFrame frame = rest();
  frame.marker_offsets(1, *marker_index("UPPER_LIP_C")) = 1.0;
  std::vector<Eigen::Vector3f> positions;
  rig.deform(frame, positions);
  const auto moved = [&](float x, float y) {
    const int v = f.vertex(x, y);
    return (positions[v] - f.mesh.positions[v]).norm();
  };
  // Across the slit the two vertices are 0.5 cm apart but ~4.5 cm apart over the skin, still
  // inside the kernel's 6 cm support: the lower lip keeps a trace (measured 4.6%), where a
  // Euclidean kernel would move it almost as much as the upper lip.
  EXPECT_GT(moved(0, -5.5f), 0.5f);
  EXPECT_LT(moved(0, -6.0f), 0.06f);
  // Skin beyond the interpolant's reach follows only the markers around it: the sheet's corner,
  // 5.6 cm of skin from the nearest marker, lies among markers that do not move.
  EXPECT_LT(moved(-7, 10), 1e-4f);
}

TEST(FaceRig, RegionsComeFromTheNearestMarker) {
  const TestFace f = test_face();
  const FaceRig rig(f.mesh);
  const auto& regions = rig.vertex_regions();
  EXPECT_EQ(regions[f.vertex(0, -6.0f)], static_cast<int>(FaceRegion::Mouth));
  EXPECT_EQ(regions[f.vertex(0, -10.5f)], static_cast<int>(FaceRegion::Chin));
  EXPECT_EQ(regions[f.vertex(0, 9.0f)], static_cast<int>(FaceRegion::Forehead));
  EXPECT_EQ(regions[f.skull], -1);
  EXPECT_EQ(regions[f.jaw], -1);
}

TEST(FaceRig, TheInsideOfTheMouthIsTheMouthRegion) {
  // The jaw probe (the last triangle but three: skull, jaw, eye and body come last) made a
  // tongue: no marker is near it, and it is no face skin.
  TestFace f = test_face();
  f.mesh.materials[f.mesh.triangle_count() - 3] = Material::Tongue;
  const FaceRig rig(f.mesh);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(rig.vertex_regions()[f.jaw + k], static_cast<int>(FaceRegion::Mouth));
  }
  EXPECT_EQ(rig.vertex_regions()[f.skull], -1);
  EXPECT_EQ(rig.vertex_regions()[f.body], -1);
  EXPECT_EQ(rig.vertex_regions()[f.vertex(0, -10.5f)], static_cast<int>(FaceRegion::Chin));
}

TEST(FaceRig, RigidPartsAndTheHeadPose) {
  const TestFace f = test_face();
  const FaceRig rig(f.mesh);
  RigFrame frame = rest();
  // Open the jaw by 0.2 rad about the hinge: the chin markers rotate about x through the pivot.
  const Eigen::Vector3d pivot(0, -1, 1);
  const Eigen::Matrix3d open = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).matrix();
  for (int m = 0; m < kMarkerCount; ++m) {
    if (marker_set()[m].region != FaceRegion::Chin) continue;
    const Eigen::Vector3d p = f.mesh.marker_position(m).cast<double>();
    frame.marker_offsets.col(m) = open * (p - pivot) + pivot - p;
  }
  frame.head.rotation_deg = {10, -20, 5};
  frame.head.translation = {1, 2, 3};
  std::vector<Eigen::Vector3f> positions;
  rig.deform(frame, positions);
  const Eigen::Matrix3d head = frame.head.rotation();
  const auto world = [&](const Eigen::Vector3d& p) { return head * p + frame.head.translation; };
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d skull = f.mesh.positions[f.skull + k].cast<double>();
    EXPECT_LT((positions[f.skull + k].cast<double>() - world(skull)).norm(), 1e-5);
    const Eigen::Vector3d eye = f.mesh.positions[f.eye + k].cast<double>();
    EXPECT_LT((positions[f.eye + k].cast<double>() - world(eye)).norm(), 1e-5);
    const Eigen::Vector3d jaw = f.mesh.positions[f.jaw + k].cast<double>();
    EXPECT_LT((positions[f.jaw + k].cast<double>() - world(open * (jaw - pivot) + pivot)).norm(),
              1e-4);
  }
  const Eigen::Vector3d body = f.mesh.positions[f.body].cast<double>();
  EXPECT_LT((positions[f.body].cast<double>() - body).norm(), 1e-6);
  const Eigen::Vector3d neck = f.mesh.positions[f.body + 1].cast<double>();
  EXPECT_LT((positions[f.body + 1].cast<double>() - 0.5 * (neck + world(neck))).norm(), 1e-5);
}

// Skin the mesh gives wholly to the mandible moves with it, where the interpolant alone would
// bend it towards the markers that hold still: here the lower lip's edge 0.5 cm from a mouth
// corner, when the jaw opens and carries the chin and lower-lip markers with it.
TEST(FaceRig, SkinTheJawOwnsFollowsItNotTheStillCorners) {
  TestFace f = test_face();
  const Eigen::Vector3d pivot(0, -1, 1);
  const Eigen::Matrix3d open = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).matrix();
  RigFrame frame = rest();
  for (const char* name :
       {"CHIN_L", "CHIN_C", "CHIN_R", "LOWER_LIP_L", "LOWER_LIP_C", "LOWER_LIP_R"}) {
    const int m = *marker_index(name);
    const Eigen::Vector3d p = f.mesh.marker_position(m).cast<double>();
    frame.marker_offsets.col(m) = open * (p - pivot) + pivot - p;
  }
  const int edge = f.vertex(2, -6);
  const Eigen::Vector3d p = f.mesh.positions[edge].cast<double>();
  const Eigen::Vector3d jaw = open * (p - pivot) + pivot - p;
  const auto error = [&](const FaceRig& rig) {
    std::vector<Eigen::Vector3f> positions;
    rig.deform(frame, positions);
    return (positions[edge].cast<double>() - p - jaw).norm();
  };
  const double alone = error(FaceRig(f.mesh));
  // The lower lip and the chin on the mandible: below the slit, between the corners.
  f.mesh.jaw_share.assign(f.mesh.vertex_count(), 0.0f);
  for (std::size_t v = 0; v < f.mesh.vertex_count(); ++v) {
    const Eigen::Vector3f& q = f.mesh.positions[v];
    if (f.mesh.parts[v] == RigPart::Face && q.y() <= -6 && std::abs(q.x()) <= 2.0f) {
      f.mesh.jaw_share[v] = 1;
    }
  }
  const FaceRig rig(f.mesh);
  const double shared = error(rig);
  std::printf(
      "[ figures  ] the lip's edge misses the jaw's motion (%.2f cm) by %.2f cm alone, "
      "by %.1e with the jaw's share\n",
      jaw.norm(), alone, shared);
  EXPECT_GT(alone, 0.5);
  EXPECT_LT(shared, 1e-4);
  // Any marker motion still lands exactly.
  RigFrame random = rest();
  Rng rng(11);
  for (Eigen::Index i = 0; i < random.marker_offsets.size(); ++i) {
    random.marker_offsets.data()[i] = rng.normal(0, 0.3);
  }
  std::vector<Eigen::Vector3f> positions;
  rig.deform(random, positions);
  for (int m = 0; m < kMarkerCount; ++m) {
    const int v = f.mesh.marker_vertices[m];
    const Eigen::Vector3f moved = positions[v] - f.mesh.positions[v];
    EXPECT_LT((moved - random.marker_offsets.col(m).cast<float>()).norm(), 1e-4f)
        << marker_set()[m].name;
  }
}

TEST(FaceRig, BlinksLerpTowardsTheShutLids) {
  TestFace f = test_face();
  f.mesh.blink_left = f.mesh.positions;
  const int lid = f.vertex(3, 3);
  f.mesh.blink_left[lid].y() -= 0.8f;
  const FaceRig rig(f.mesh);
  RigFrame frame = rest();
  frame.blink_left = 0.25;
  std::vector<Eigen::Vector3f> positions;
  rig.deform(frame, positions);
  EXPECT_NEAR(positions[lid].y() - f.mesh.positions[lid].y(), -0.2f, 1e-5f);
  frame.blink_left = 1.5;
  EXPECT_THROW(rig.deform(frame, positions), Error);
}

// A "smile" shape raises the face sheet by a smooth field and moves the jaw probe forward.
// Driven by exactly what the shape does at the markers, the rig reproduces the shape
// everywhere (the interpolant has nothing left to add, and the jaw's hinge sees no residual);
// with one marker moved further, that marker still lands on its captured position.
TEST(FaceRig, ExpressionShapesFirstTheMarkerInterpolantOnWhatTheyLeave) {
  TestFace f = test_face();
  ExpressionShape smile{"mouthSmileLeft", {}, {}};
  for (std::size_t v = 0; v < f.mesh.vertex_count(); ++v) {
    const Eigen::Vector3f& p = f.mesh.positions[v];
    if (f.mesh.parts[v] == RigPart::Face) {
      smile.vertices.push_back(static_cast<int>(v));
      smile.deltas.emplace_back(0.05f * p.x(), 0.3f * std::exp(-p.squaredNorm() / 50), 0);
    } else if (f.mesh.parts[v] == RigPart::Jaw) {
      smile.vertices.push_back(static_cast<int>(v));
      smile.deltas.emplace_back(0, 0, 0.2f);
    }
  }
  f.mesh.expressions.push_back(smile);
  const FaceRig rig(f.mesh);
  RigFrame frame = rest();
  frame.expression_weights = Eigen::VectorXd::Constant(1, 0.7);
  frame.marker_offsets = rig.expressions().marker_displacement(frame.expression_weights);
  std::vector<Eigen::Vector3f> positions;
  rig.deform(frame, positions);
  for (std::size_t k = 0; k < smile.vertices.size(); ++k) {
    const int v = smile.vertices[k];
    EXPECT_LT((positions[v] - f.mesh.positions[v] - 0.7f * smile.deltas[k]).norm(), 1e-5f) << v;
  }
  EXPECT_LT((positions[f.skull] - f.mesh.positions[f.skull]).norm(), 1e-6f);

  const int lip = *marker_index("UPPER_LIP_C");
  frame.marker_offsets.col(lip) += Eigen::Vector3d(0, 0.4, 0.1);
  rig.deform(frame, positions);
  const int v = f.mesh.marker_vertices[lip];
  EXPECT_LT(
      (positions[v] - f.mesh.positions[v] - frame.marker_offsets.col(lip).cast<float>()).norm(),
      1e-5f);
  frame.expression_weights = Eigen::VectorXd::Zero(2);
  EXPECT_THROW(rig.deform(frame, positions), Error);
}

TEST(FaceRig, RejectsBadFramesAndMeshes) {
  TestFace f = test_face();
  const FaceRig rig(f.mesh);
  std::vector<Eigen::Vector3f> positions;
  RigFrame frame = rest();
  frame.marker_offsets.resize(3, 5);
  EXPECT_THROW(rig.deform(frame, positions), Error);
  frame = rest();
  frame.marker_offsets(0, 0) = std::nan("");
  EXPECT_THROW(rig.deform(frame, positions), Error);
  frame = rest();
  frame.head.rotation_deg.x() = INFINITY;
  EXPECT_THROW(rig.deform(frame, positions), Error);
  f.mesh.marker_vertices[3] = f.mesh.marker_vertices[4];  // two markers on one vertex
  EXPECT_THROW(FaceRig{f.mesh}, Error);
  f = test_face();
  f.mesh.marker_vertices[0] = f.skull;
  EXPECT_THROW(FaceRig{f.mesh}, Error);
  f = test_face();
  f.mesh.jaw_share.assign(f.mesh.vertex_count() - 1, 0.0f);  // one short
  EXPECT_THROW(FaceRig{f.mesh}, Error);
  f.mesh.jaw_share.assign(f.mesh.vertex_count(), 0.0f);
  f.mesh.jaw_share[5] = 1.5f;
  EXPECT_THROW(FaceRig{f.mesh}, Error);
}

}  // namespace
}  // namespace lasyn
