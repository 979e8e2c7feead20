#include "avatar/mesh_import.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;

class MeshImport : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lasyn_mesh_import_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }

  // A 7 x 6 grid of quads in z = 10 (x = 0..6, y = 0..5) with material "Skin", plus two
  // "Enamel" pieces below (an upper tooth quad at y = -1 and a lower one at y = -3) and an
  // "Shell" triangle that shares the grid's corner vertex. OBJ vertex v of the grid is at
  // x = v % 7, y = v / 7.
  fs::path write_obj(double z_shift = 0, bool extra_face = false) const {
    write("m.mtl", "newmtl Skin\nKd 0.8 0.5 0.4\nnewmtl Enamel\nKd 0.9 0.9 0.9\nnewmtl Shell\n");
    std::string obj = "mtllib m.mtl\n";
    for (int v = 0; v < 42; ++v) {
      obj += "v " + std::to_string(v % 7) + " " + std::to_string(v / 7) + " " +
             std::to_string(10 + (v == 40 ? z_shift : 0)) + "\n";
    }
    obj += "v 0 -1 9\nv 1 -1 9\nv 1 -0.5 9\nv 0 -0.5 9\n";  // 43..46 (1-based)
    obj += "v 0 -3 9\nv 1 -3 9\nv 1 -2.5 9\nv 0 -2.5 9\n";  // 47..50
    obj += "v -1 0 10\nv -1 -1 10\n";                       // 51, 52
    obj += "usemtl Skin\n";
    for (int j = 0; j < 5; ++j) {
      for (int i = 0; i < 6; ++i) {
        const int a = j * 7 + i + 1;
        obj += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " " +
               std::to_string(a + 8) + " " + std::to_string(a + 7) + "\n";
      }
    }
    obj += "usemtl Enamel\nf 43 44 45 46\nf 47 48 49 50\n";
    obj += "usemtl Shell\nf 51 1 52\n";
    if (extra_face) obj += "f 51 52 43\n";
    return write("head.obj", obj);
  }

  SceneAvatar avatar(const fs::path& mesh) const {
    SceneAvatar a;
    a.kind = SceneAvatar::Kind::Mesh;
    a.mesh = mesh;
    a.materials = {{"Skin", "skin"}, {"Enamel", "teeth"}, {"Shell", "hidden"}};
    a.parts = {{"Enamel", "teeth"}, {"Shell", "skull"}};
    for (int m = 0; m < kMarkerCount; ++m) {
      MarkerAnchor anchor{std::string(marker_set()[m].name), std::nullopt, std::nullopt};
      if (m == 0) {
        anchor.point = Eigen::Vector3d(5.1, 4.2, 11);  // nearest: the grid vertex (5, 4)
      } else {
        anchor.vertex = m + 1;
      }
      a.markers.push_back(anchor);
    }
    return a;
  }

  fs::path dir_;
};

// The imported index of the vertex at p (the importer numbers vertices by first use).
int index_of(const AvatarMesh& mesh, const Eigen::Vector3f& p) {
  const auto found = std::find_if(mesh.positions.begin(), mesh.positions.end(),
                                  [&](const Eigen::Vector3f& q) { return (q - p).norm() < 1e-5f; });
  return found == mesh.positions.end() ? -1 : static_cast<int>(found - mesh.positions.begin());
}

// The grid vertices in order of first use by the faces, as the importer numbers them.
std::vector<int> first_use_order() {
  std::vector<int> order;
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 6; ++i) {
      const int a = j * 7 + i;
      for (const int v : {a, a + 1, a + 8, a + 7}) {
        if (std::find(order.begin(), order.end(), v) == order.end()) order.push_back(v);
      }
    }
  }
  return order;
}

TEST_F(MeshImport, ReadsWeldsAndBindsAnObj) {
  const AvatarMesh mesh = import_avatar(avatar(write_obj()), "scene.json");
  // 42 grid + 8 enamel + 2 shell vertices; the shell's corner is the grid's vertex 0.
  ASSERT_EQ(mesh.vertex_count(), 52u);
  const std::vector<int> order = first_use_order();
  for (int k = 0; k < 42; ++k) {
    EXPECT_EQ(mesh.positions[k], Eigen::Vector3f(order[k] % 7, order[k] / 7, 10)) << k;
  }
  EXPECT_EQ(mesh.triangle_count(), 2u * 30 + 2 * 2);  // quads split, the shell hidden
  EXPECT_EQ(mesh.materials.front(), Material::Skin);
  EXPECT_EQ(mesh.materials.back(), Material::Teeth);
  EXPECT_NEAR(mesh.albedo[10].x(), 0.8f, 1e-6f);
  EXPECT_NEAR(mesh.albedo[45].x(), 0.9f, 1e-6f);
  // The shared corner takes the shell's rigid part; the teeth split into upper and lower rows.
  EXPECT_EQ(mesh.parts[0], RigPart::Skull);
  EXPECT_EQ(mesh.parts[1], RigPart::Face);
  EXPECT_EQ(mesh.parts[42], RigPart::Skull);
  EXPECT_EQ(mesh.parts[46], RigPart::Jaw);
  EXPECT_EQ(mesh.marker_vertices[0], index_of(mesh, {5, 4, 10}));
  EXPECT_EQ(mesh.marker_vertices[1], 2);
  EXPECT_TRUE(mesh.jaw_pivot.allFinite());
  EXPECT_THAT(mesh.head_weight, ::testing::Each(1.0f));
}

TEST_F(MeshImport, AppliesTheTransformAndReadsBlinkShapes) {
  SceneAvatar a = avatar(write_obj());
  const fs::path original = dir_ / "neutral.obj";
  fs::rename(a.mesh, original);
  a.mesh = original;
  write_obj(-0.5);
  a.blink_left = dir_ / "head.obj";  // vertex 40 moves back by 0.5
  a.scale = 2.0;
  a.rotation_deg = {0, 90, 0};  // R = Ry(90): x -> -z, z -> x
  a.translation = {1, 2, 3};
  a.jaw_pivot = Eigen::Vector3d(0, 0, 0);
  const AvatarMesh mesh = import_avatar(a, "scene.json");
  const auto expected = [](Eigen::Vector3f p) {
    return Eigen::Vector3f(2 * p.z() + 1, 2 * p.y() + 2, -2 * p.x() + 3);
  };
  EXPECT_GE(index_of(mesh, expected({1, 1, 10})), 0);
  EXPECT_LT((mesh.jaw_pivot - Eigen::Vector3f(1, 2, 3)).norm(), 1e-5f);
  ASSERT_EQ(mesh.blink_left.size(), mesh.vertex_count());
  const int moved = index_of(mesh, expected({5, 5, 10}));
  ASSERT_GE(moved, 0);
  EXPECT_LT((mesh.blink_left[moved] - expected({5, 5, 9.5f})).norm(), 1e-4f);
  const int still = index_of(mesh, expected({4, 5, 10}));
  EXPECT_EQ(mesh.blink_left[still], mesh.positions[still]);
  EXPECT_TRUE(mesh.blink_right.empty());
}

TEST_F(MeshImport, ReadsPlyVertexColours) {
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 42\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 30\nproperty list uchar int vertex_indices\nend_header\n";
  for (int v = 0; v < 42; ++v) {
    ply += std::to_string(v % 7) + " " + std::to_string(v / 7) + " 10 255 0 51\n";
  }
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 6; ++i) {
      const int a = j * 7 + i;
      ply += "4 " + std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + 8) +
             " " + std::to_string(a + 7) + "\n";
    }
  }
  SceneAvatar a = avatar(write("head.ply", ply));
  a.materials.clear();
  a.parts.clear();
  const AvatarMesh mesh = import_avatar(a, "scene.json");
  EXPECT_EQ(mesh.vertex_count(), 42u);
  EXPECT_EQ(mesh.triangle_count(), 60u);
  EXPECT_NEAR(mesh.albedo[5].x(), 1.0f, 1e-6f);
  EXPECT_NEAR(mesh.albedo[5].z(), 0.2f, 1e-6f);
}

TEST_F(MeshImport, BadEntriesNameTheFiles) {
  const fs::path obj = write_obj();
  const auto fails = [](const SceneAvatar& a, const std::string& what) {
    try {
      import_avatar(a, "scenes/x.json");
      ADD_FAILURE() << "no error for " << what;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("scenes/x.json")) << what;
      EXPECT_THAT(e.what(), ::testing::HasSubstr(".obj")) << what;
    }
  };
  SceneAvatar a = avatar(obj);
  a.materials["Skn"] = "skin";
  fails(a, "a material the mesh lacks");
  a = avatar(obj);
  a.materials["Skin"] = "chrome";
  fails(a, "an unknown lasyn material");
  a = avatar(obj);
  a.parts["Skin"] = "tail";
  fails(a, "an unknown part");
  a = avatar(obj);
  a.markers.pop_back();
  fails(a, "a missing marker");
  a = avatar(obj);
  a.markers[1].vertex = 999;
  fails(a, "a vertex out of range");
  a = avatar(obj);
  a.markers[1].vertex = 42;  // a tooth
  fails(a, "a marker off the face");
  a = avatar(obj);
  a.mesh = dir_ / "absent.obj";
  fails(a, "a missing file");
  a = avatar(obj);
  const fs::path neutral = dir_ / "neutral.obj";
  fs::rename(obj, neutral);
  a.mesh = neutral;
  a.blink_left = write_obj(0, true);
  fails(a, "a blink shape of another topology");
}

}  // namespace
}  // namespace lasyn
