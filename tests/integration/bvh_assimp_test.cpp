// Oracle test: lasyn's BVH parser and forward kinematics against assimp's BVH importer, on every
// frame of every real CMU file that Debian's assimp-testmodels ships.
//
// assimp names End Sites "EndSite_<joint>", keeps each joint's OFFSET in the node transform,
// and stores per frame a position key (joints with 6 channels) and a rotation quaternion, all in
// single precision. World positions here are accumulated in double from those float keys, so
// the differences measure assimp's float rounding, plus any disagreement in conventions.

#include <assimp/config.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/files.hpp"
#include "formats/bvh.hpp"
#include "formats/bvh_kinematics.hpp"
#include "tests/support/oracles.hpp"

namespace lasyn {
namespace {
using testing_support::missing_files;
using testing_support::oracle_missing;

namespace fs = std::filesystem;

const fs::path kModels = "/usr/share/assimp/models/BVH";

// Relative to the largest coordinate of the file's motion: assimp's floats carry about 7
// significant digits, and rounding accumulates a little along a chain of joints. The three CMU
// files show at most 4.2e-7.
constexpr double kRelativeTolerance = 2e-6;

std::vector<fs::path> bvh_files() {
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(kModels)) {
    if (entry.path().extension() == ".bvh") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The scene's nodes with each one's parent position in the list (parents come first), gathered
// without recursion.
struct FlatNode {
  const aiNode* node;
  int parent;
};

std::vector<FlatNode> flatten(const aiNode* root) {
  std::vector<FlatNode> nodes = {{root, -1}};
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    for (unsigned c = 0; c < nodes[i].node->mNumChildren; ++c) {
      nodes.push_back({nodes[i].node->mChildren[c], static_cast<int>(i)});
    }
  }
  return nodes;
}

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d result;
  result << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return result;
}

// The local transform assimp gives `node` at `frame`: from its animation channel when it has
// one (position key, or the single constant key; rotation key), else its node transform.
Eigen::Matrix4d assimp_local(const aiNode* node, const aiNodeAnim* channel, unsigned frame) {
  if (channel == nullptr) return to_eigen(node->mTransformation);
  const aiVectorKey& position = channel->mPositionKeys[channel->mNumPositionKeys == 1 ? 0 : frame];
  const aiMatrix3x3 rotation = channel->mRotationKeys[frame].mValue.GetMatrix();
  Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
  local.block<3, 3>(0, 0) = to_eigen(aiMatrix4x4(rotation)).block<3, 3>(0, 0);
  local.block<3, 1>(0, 3) << position.mValue.x, position.mValue.y, position.mValue.z;
  return local;
}

struct Comparison {
  double worst_error = 0;
  double scale = 0;
};

class AssimpScene {
 public:
  explicit AssimpScene(const aiScene& scene) : nodes_(flatten(scene.mRootNode)) {
    const aiAnimation& animation = *scene.mAnimations[0];
    for (unsigned c = 0; c < animation.mNumChannels; ++c) {
      channels_[animation.mChannels[c]->mNodeName.C_Str()] = animation.mChannels[c];
    }
    for (std::size_t i = 0; i < nodes_.size(); ++i) index_[nodes_[i].node->mName.C_Str()] = i;
  }

  const std::vector<FlatNode>& nodes() const { return nodes_; }
  const std::map<std::string, const aiNodeAnim*>& channels() const { return channels_; }
  // Position of the named node in nodes(), or -1.
  int find(const std::string& name) const {
    const auto found = index_.find(name);
    return found == index_.end() ? -1 : static_cast<int>(found->second);
  }

  // World position of every node at `frame`, in nodes() order.
  std::vector<Eigen::Vector3d> world_positions(unsigned frame) const {
    std::vector<Eigen::Matrix4d> world(nodes_.size());
    std::vector<Eigen::Vector3d> positions(nodes_.size());
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      const auto channel = channels_.find(nodes_[i].node->mName.C_Str());
      const Eigen::Matrix4d local = assimp_local(
          nodes_[i].node, channel == channels_.end() ? nullptr : channel->second, frame);
      world[i] =
          nodes_[i].parent < 0 ? local : world[static_cast<std::size_t>(nodes_[i].parent)] * local;
      positions[i] = world[i].block<3, 1>(0, 3);
    }
    return positions;
  }

 private:
  std::vector<FlatNode> nodes_;
  std::map<std::string, const aiNodeAnim*> channels_;
  std::map<std::string, std::size_t> index_;
};

// Which assimp node stands for each lasyn point (joints, then End Sites as bvh_trajectories
// lists them).
std::vector<int> map_points(const Bvh& bvh, const AssimpScene& scene) {
  std::vector<int> points;
  for (const BvhJoint& joint : bvh.joints) points.push_back(scene.find(joint.name));
  for (const int j : bvh_end_site_joints(bvh)) {
    points.push_back(scene.find("EndSite_" + bvh.joints[static_cast<std::size_t>(j)].name));
  }
  return points;
}

void check_structure(const Bvh& bvh, const aiScene& scene, const AssimpScene& flat) {
  ASSERT_EQ(scene.mNumAnimations, 1u);
  const aiAnimation& animation = *scene.mAnimations[0];
  EXPECT_EQ(animation.mNumChannels, bvh.joints.size());
  EXPECT_EQ(flat.nodes().size(), bvh.joints.size() + bvh_end_site_joints(bvh).size());
  for (const auto& [name, channel] : flat.channels()) {
    EXPECT_EQ(channel->mNumRotationKeys, bvh.frame_count) << name;
  }
  EXPECT_EQ(animation.mDuration + 1, static_cast<double>(bvh.frame_count));
  // assimp stores 1 / (float)frame_time.
  EXPECT_NEAR(1.0 / animation.mTicksPerSecond, bvh.frame_time, bvh.frame_time * 1e-6);
  for (const BvhJoint& joint : bvh.joints) {
    const int node = flat.find(joint.name);
    ASSERT_GE(node, 0) << joint.name;
    const int parent = flat.nodes()[static_cast<std::size_t>(node)].parent;
    const std::string parent_name =
        parent < 0 ? std::string()
                   : flat.nodes()[static_cast<std::size_t>(parent)].node->mName.C_Str();
    EXPECT_EQ(parent_name, joint.parent < 0
                               ? std::string()
                               : bvh.joints[static_cast<std::size_t>(joint.parent)].name);
  }
}

Comparison compare_positions(const Bvh& bvh, const AssimpScene& scene) {
  const Eigen::MatrixXd ours = bvh_trajectories(bvh, BvhPoints::joints_and_end_sites);
  const std::vector<int> points = map_points(bvh, scene);
  Comparison result;
  result.scale = ours.cwiseAbs().maxCoeff();
  for (std::size_t p = 0; p < points.size(); ++p) {
    EXPECT_GE(points[p], 0) << "point " << p << " has no assimp node";
    if (points[p] < 0) return result;
  }
  for (std::size_t f = 0; f < bvh.frame_count; ++f) {
    const std::vector<Eigen::Vector3d> theirs = scene.world_positions(static_cast<unsigned>(f));
    for (std::size_t p = 0; p < points.size(); ++p) {
      const Eigen::Vector3d mine =
          ours.block<1, 3>(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(3 * p))
              .transpose();
      const double error =
          (mine - theirs[static_cast<std::size_t>(points[p])]).cwiseAbs().maxCoeff();
      result.worst_error = std::max(result.worst_error, error);
    }
  }
  return result;
}

TEST(BvhAssimp, WorldPositionsAgreeOnEveryFrameOfEveryCmuFile) {
  if (oracle_missing(missing_files({kModels}))) return;
  ASSERT_TRUE(fs::is_directory(kModels))
      << kModels << " is missing: install assimp-testmodels (ci/install-deps)";
  const std::vector<fs::path> files = bvh_files();
  ASSERT_FALSE(files.empty()) << "no .bvh file in " << kModels;
  int compared = 0;
  double worst_relative = 0;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    Assimp::Importer importer;
    importer.SetPropertyInteger(AI_CONFIG_IMPORT_NO_SKELETON_MESHES, 1);
    const aiScene* scene = importer.ReadFile(file.string(), 0);
    if (scene == nullptr) {
      std::cout << file.filename().string() << ": assimp cannot load it ("
                << importer.GetErrorString() << "), skipped\n";
      continue;
    }
    // Boxing_Toes.bvh declares 3069 frames and holds 3070: both readers take the declared ones.
    const Bvh bvh = read_bvh(file);
    if (bvh.surplus_frames > 0)
      std::cout << file.filename().string() << ": " << bvh.surplus_frames
                << " surplus frame lines ignored\n";
    const AssimpScene flat(*scene);
    check_structure(bvh, *scene, flat);
    const Comparison comparison = compare_positions(bvh, flat);
    const double relative = comparison.worst_error / comparison.scale;
    std::cout << file.filename().string() << ": " << bvh.joints.size() << " joints, "
              << bvh_end_site_joints(bvh).size() << " End Sites, " << bvh.frame_count
              << " frames; worst coordinate difference " << comparison.worst_error << " at scale "
              << comparison.scale << " (relative " << relative << ")\n";
    EXPECT_LE(relative, kRelativeTolerance);
    worst_relative = std::max(worst_relative, relative);
    ++compared;
  }
  EXPECT_GT(compared, 0) << "assimp loaded none of the files";
  std::cout << "worst relative difference over " << compared << " files: " << worst_relative
            << "\n";
}

}  // namespace
}  // namespace lasyn
