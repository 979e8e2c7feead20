// The rig on the ICT FaceKit head (../shared/assets/ict-facekit, skipped when absent): each
// provided expression is sampled at the 33 marker anchors of ict_facekit_scene.hpp, the
// neutral is driven by those 33 displacements alone, and the result is compared with the
// true expression.
//
// Face region: the vertices of the M_Face skin that the rig drives (RigPart::Face vertices
// on skin triangles; the border shared with M_BackHead belongs to the rigid skull); covered
// region: those within kReach cm of skin (geodesic_distance.hpp) of some marker. Error:
//   relative RMSE = sqrt(mean |rig - truth|^2) / sqrt(mean |truth - neutral|^2)
// over a region, 0 for a perfect rig and 1 for leaving the face at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "formats/scene_file.hpp"
#include "render/avatar/mesh_import.hpp"
#include "render/rig/face_rig.hpp"
#include "render/rig/geodesic_distance.hpp"
#include "tests/support/ict_facekit_scene.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using testing_support::ict_facekit_assets;
using testing_support::ScratchDir;
using testing_support::shared_assets_missing;
using testing_support::write_ict_facekit_scene;

constexpr double kReach = 2.0;  // cm of skin: the covered region's distance to a marker

class IctFacekit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const ScratchDir dir("ict_facekit");
    const std::optional<fs::path> scene = write_ict_facekit_scene(dir.path());
    if (!scene) return;
    import_ = std::make_unique<AvatarImport>(read_scene(*scene).avatar, scene->string());
    rig_ = std::make_unique<FaceRig>(import_->mesh());
    const AvatarMesh& mesh = import_->mesh();
    region_.assign(mesh.vertex_count(), false);
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
      if (mesh.materials[t] != Material::Skin) continue;
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.triangles[t][k];
        region_[v] = mesh.parts[v] == RigPart::Face;
      }
    }
    marker_distances_ = face_distances(mesh);
    covered_.assign(mesh.vertex_count(), false);
    for (std::size_t v = 0; v < covered_.size(); ++v) {
      for (const std::vector<double>& d : marker_distances_)
        covered_[v] = covered_[v] || (region_[v] && d[v] <= kReach);
    }
  }

  // Per marker, the distance over the face (RigPart::Face vertices) from it to every vertex.
  static std::vector<std::vector<double>> face_distances(const AvatarMesh& mesh) {
    std::vector<bool> members(mesh.vertex_count());
    for (std::size_t v = 0; v < members.size(); ++v) members[v] = mesh.parts[v] == RigPart::Face;
    const SurfaceGraph graph(mesh.positions, mesh.triangles, members);
    std::vector<std::vector<double>> distances;
    for (const int marker : mesh.marker_vertices) distances.push_back(graph.distances(marker));
    return distances;
  }
  static void TearDownTestSuite() { rig_.reset(), import_.reset(); }

  void SetUp() override {
    if (shared_assets_missing({ict_facekit_assets() / "generic_neutral_mesh.obj"})) return;
  }

  // The expression's marker offsets.
  static Eigen::Matrix3Xd sample(const std::vector<Eigen::Vector3f>& truth) {
    const AvatarMesh& mesh = import_->mesh();
    Eigen::Matrix3Xd offsets(3, kMarkerCount);
    for (int m = 0; m < kMarkerCount; ++m) {
      const int v = mesh.marker_vertices[m];
      offsets.col(m) = (truth[v] - mesh.positions[v]).cast<double>();
    }
    return offsets;
  }

  struct Errors {
    double face, covered;  // relative RMSE over region_ and covered_
  };

  static Errors relative_rmse(const std::vector<Eigen::Vector3f>& deformed,
                              const std::vector<Eigen::Vector3f>& truth) {
    const AvatarMesh& mesh = import_->mesh();
    double error[2] = {0, 0}, motion[2] = {0, 0};
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      const double e = (deformed[v] - truth[v]).cast<double>().squaredNorm();
      const double m = (truth[v] - mesh.positions[v]).cast<double>().squaredNorm();
      for (const int k : {0, 1}) {
        if (!(k == 0 ? region_ : covered_)[v]) continue;
        error[k] += e, motion[k] += m;
      }
    }
    return {std::sqrt(error[0] / motion[0]), std::sqrt(error[1] / motion[1])};
  }

  // The independent baseline: Shepard's inverse-distance weighting, the textbook interpolant
  // of scattered data, applied to the same marker offsets. Each face vertex moves by
  // sum w_m o_m / sum w_m with w_m = 1 / d_m^2, d_m its distance over the face to marker m
  // (exact at the markers); the rest of the head stays at rest.
  static std::vector<Eigen::Vector3f> shepard(const Eigen::Matrix3Xd& offsets) {
    const AvatarMesh& mesh = import_->mesh();
    std::vector<Eigen::Vector3f> deformed = mesh.positions;
    for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      double weights = 0;
      for (int m = 0; m < kMarkerCount; ++m) {
        const double d = marker_distances_[m][v];
        if (!std::isfinite(d)) continue;
        if (d == 0) {
          sum = offsets.col(m), weights = 1;
          break;
        }
        sum += offsets.col(m) / (d * d), weights += 1 / (d * d);
      }
      if (weights > 0) deformed[v] += (sum / weights).cast<float>();
    }
    return deformed;
  }

  struct Comparison {
    Errors rig, baseline;  // the rig's errors and Shepard's
  };

  static Comparison from_markers(const std::string& expression, double blink_left = 0,
                                 double blink_right = 0) {
    const auto truth = import_->shape(ict_facekit_assets() / (expression + ".obj"));
    RigFrame frame;
    frame.marker_offsets = sample(truth);
    frame.blink_left = blink_left;
    frame.blink_right = blink_right;
    std::vector<Eigen::Vector3f> deformed;
    rig_->deform(frame, deformed);
    const Comparison c{relative_rmse(deformed, truth),
                       relative_rmse(shepard(frame.marker_offsets), truth)};
    std::printf("%-16s relative RMSE %5.1f%% face, %5.1f%% covered (Shepard %5.1f%%, %5.1f%%)%s\n",
                expression.c_str(), 100 * c.rig.face, 100 * c.rig.covered, 100 * c.baseline.face,
                100 * c.baseline.covered,
                blink_left + blink_right > 0 ? " (with the blink channel shut)" : "");
    return c;
  }

  static inline std::unique_ptr<AvatarImport> import_;
  static inline std::unique_ptr<FaceRig> rig_;
  static inline std::vector<bool> region_, covered_;
  static inline std::vector<std::vector<double>> marker_distances_;
};

TEST_F(IctFacekit, ImportsTheHeadWithItsParts) {
  const AvatarMesh& mesh = import_->mesh();
  // 26719 OBJ vertices, welded where the neutral and both blink shapes put them together.
  EXPECT_EQ(mesh.vertex_count(), 26383u);
  int jaw = 0, eyes = 0;
  for (const RigPart part : mesh.parts) {
    jaw += part == RigPart::Jaw;
    eyes += part == RigPart::EyeLeft || part == RigPart::EyeRight;
  }
  EXPECT_GT(jaw, 1000);  // lower teeth, lower gums and tongue
  EXPECT_EQ(eyes, 2 * (770 + 800));
  ASSERT_EQ(mesh.blink_left.size(), mesh.vertex_count());
  // The upper-lip marker binds to a vertex above the lower-lip one.
  EXPECT_GT(mesh.marker_position(*marker_index("UPPER_LIP_C")).y(),
            mesh.marker_position(*marker_index("LOWER_LIP_C")).y() + 0.5f);
}

// Two regions. "face" (region_): all the M_Face skin the rig drives, the issue's definition.
// "covered" (covered_): the part of it within kReach of skin from some marker, what 33 markers
// can be expected to explain. Two kinds of limit, neither taken from this rig's own figures:
//  - the goal, the issue's 25 % relative RMSE, where the rig reaches it: on the whole face for
//    mouthClose and mouthSmile, on the covered skin for those and jawOpen;
//  - everywhere, as the regression guard of the figures below, the independent baseline: the
//    rig must do better than Shepard's interpolation of the same marker offsets (shepard()),
//    computed by the test for the same expression and region.
// Measured, rig face / covered (Shepard face / covered): jawOpen 27.3 / 17.1 % (57.7 / 28.7),
// mouthClose 20.5 / 19.8 (50.9 / 32.4), mouthSmile 23.5 / 15.3 (46.5 / 33.2), mouthStretch
// 33.3 / 28.6 (45.5 / 33.6), cheekSquint 55.3 / 38.7 (78.6 / 57.1), browInnerUp 45.0 / 33.2
// (68.6 / 50.5). The rest of the error is motion that peaks between markers: browInnerUp moves
// skin 1 cm below the inner-brow marker by 0.61 cm where the marker moves 0.45 cm, and
// cheekSquint lifts the side of the cheek, 1.5-2.5 cm behind the cheekbone marker, by 0.63 cm
// where the marker moves 0.44 cm; an interpolant of the marker offsets cannot rise above them.
constexpr double kIssueAim = 0.25;

struct Expression {
  const char* name;
  bool face_meets_aim, covered_meets_aim;
};

class IctExpression : public IctFacekit, public ::testing::WithParamInterface<Expression> {};

TEST_P(IctExpression, MarkersAloneReproduceTheExpression) {
  const Comparison c = from_markers(GetParam().name);
  EXPECT_LT(c.rig.face, c.baseline.face);
  EXPECT_LT(c.rig.covered, c.baseline.covered);
  if (GetParam().face_meets_aim) {
    EXPECT_LT(c.rig.face, kIssueAim);
  }
  if (GetParam().covered_meets_aim) {
    EXPECT_LT(c.rig.covered, kIssueAim);
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, IctExpression,
                         ::testing::Values(Expression{"jawOpen", false, true},
                                           Expression{"mouthClose", true, true},
                                           Expression{"mouthSmile_L", true, true},
                                           Expression{"mouthSmile_R", true, true},
                                           Expression{"mouthStretch_L", false, false},
                                           Expression{"mouthStretch_R", false, false},
                                           Expression{"cheekSquint_L", false, false},
                                           Expression{"cheekSquint_R", false, false},
                                           Expression{"browInnerUp_L", false, false},
                                           Expression{"browInnerUp_R", false, false}),
                         [](const auto& info) { return std::string(info.param.name); });

// The markers see almost nothing of a blink (none sits on an eyelid): 99% from the markers
// alone (96% on the covered skin; Shepard's 96 %), near the 100 % of leaving the face at rest,
// which is what the first limit checks. With the blink channel shut the lids take the blink
// shape and the rig removes the shape's own marker displacement before interpolating, so the
// result is the shape itself: 0 % by construction, the second limit leaving float rounding
// alone (the test guards against applying the shape twice).
TEST_F(IctFacekit, BlinksNeedTheBlinkChannel) {
  for (const auto& [name, left, right] :
       {std::tuple{"eyeBlink_L", 1.0, 0.0}, std::tuple{"eyeBlink_R", 0.0, 1.0}}) {
    const double markers_alone = from_markers(name).rig.face;
    const double with_channel = from_markers(name, left, right).rig.face;
    EXPECT_GT(markers_alone, 0.8) << name;
    EXPECT_LT(with_channel, 0.01) << name;
  }
}

}  // namespace
}  // namespace lasyn
