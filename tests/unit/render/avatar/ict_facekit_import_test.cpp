// The ICT FaceKit head (../shared/assets/ict-facekit, skipped when absent) comes in two ways that
// must agree: the glb with its 53 morph targets, and the neutral OBJ with the kit's expression
// OBJs as the scene's expressions. The two files number their vertices differently, so they
// are matched by neutral position: every vertex of the OBJ import must find a vertex of the glb
// import at its place that every expression moves the same way. A weld by the neutral alone
// (assimp issue #5353) fails this where the lips or lids touch at rest and part in a shape.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <tuple>

#include "formats/scene_file.hpp"
#include "render/avatar/mesh_import.hpp"
#include "tests/support/ict_facekit_scene.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

using testing_support::ict_facekit_assets;
using testing_support::ict_facekit_expression_files;
using testing_support::IctHead;
using testing_support::ScratchDir;
using testing_support::shared_assets_missing;
using testing_support::write_ict_facekit_scene;

AvatarMesh import_ict(IctHead head) {
  const ScratchDir dir("ict_facekit_import");
  const auto scene = write_ict_facekit_scene(dir.path(), head);
  return import_avatar(read_scene(*scene).avatar, scene->string());
}

// Per vertex, each named expression's displacement (zero where it does not move the vertex).
std::vector<std::vector<Eigen::Vector3f>> displacements(const AvatarMesh& mesh,
                                                        const std::vector<std::string>& names) {
  std::vector<std::vector<Eigen::Vector3f>> per_vertex(
      mesh.vertex_count(), std::vector<Eigen::Vector3f>(names.size(), Eigen::Vector3f::Zero()));
  for (std::size_t n = 0; n < names.size(); ++n) {
    for (const ExpressionShape& shape : mesh.expressions) {
      if (shape.name != names[n]) continue;
      for (std::size_t k = 0; k < shape.vertices.size(); ++k)
        per_vertex[shape.vertices[k]][n] = shape.deltas[k];
    }
  }
  return per_vertex;
}

// Vertices by the 1e-3 cm cell their neutral position falls in.
using Cell = std::tuple<int, int, int>;
Cell cell_of(const Eigen::Vector3f& p, int dx = 0, int dy = 0, int dz = 0) {
  const Eigen::Vector3i c = (p / 1e-3f).array().floor().cast<int>();
  return {c.x() + dx, c.y() + dy, c.z() + dz};
}

// The vertices of `mesh` within 1e-4 cm of p.
std::vector<int> near(const std::multimap<Cell, int>& cells, const AvatarMesh& mesh,
                      const Eigen::Vector3f& p) {
  std::vector<int> found;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const auto [first, last] = cells.equal_range(cell_of(p, dx, dy, dz));
        for (auto it = first; it != last; ++it) {
          if ((mesh.positions[it->second] - p).norm() < 1e-4f) found.push_back(it->second);
        }
      }
    }
  }
  return found;
}

TEST(IctFacekitImport, TheGlbsMorphTargetsAreTheKitsExpressions) {
  if (shared_assets_missing({ict_facekit_assets() / "ict-facekit-arkit.glb"})) return;
  const AvatarMesh glb = import_ict(IctHead::Gltf);
  const AvatarMesh obj = import_ict(IctHead::ObjWithExpressions);
  ASSERT_EQ(glb.expressions.size(), 53u);
  EXPECT_EQ(glb.expressions.front().name, "browDown_L");
  EXPECT_EQ(glb.blink_left.size(), glb.vertex_count());  // from eyeBlink_L, there being no file
  EXPECT_EQ(glb.blink_right.size(), glb.vertex_count());
  std::printf("vertices: OBJ with 10 expressions and 2 blinks %zu, glb with 53 targets %zu\n",
              obj.vertex_count(), glb.vertex_count());
  EXPECT_GE(glb.vertex_count(), obj.vertex_count());

  const std::vector<std::string>& names = ict_facekit_expression_files();
  const auto glb_moves = displacements(glb, names);
  const auto obj_moves = displacements(obj, names);
  std::multimap<Cell, int> glb_cells;
  for (std::size_t v = 0; v < glb.vertex_count(); ++v)
    glb_cells.emplace(cell_of(glb.positions[v]), static_cast<int>(v));
  int unmatched = 0, unplaced = 0;
  for (std::size_t u = 0; u < obj.vertex_count(); ++u) {
    const std::vector<int> candidates = near(glb_cells, glb, obj.positions[u]);
    bool matched = false;
    for (const int v : candidates) {
      bool same = true;
      for (std::size_t n = 0; n < names.size(); ++n)
        same = same && (glb_moves[v][n] - obj_moves[u][n]).norm() < 1e-4f;
      matched = matched || same;
    }
    unmatched += !matched;
    unplaced += candidates.empty();
  }
  EXPECT_EQ(unplaced, 0);
  EXPECT_EQ(unmatched, 0);
}

}  // namespace
}  // namespace lasyn
