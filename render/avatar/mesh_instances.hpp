#pragma once

// The meshes of an imported file where its nodes put them, corner by corner, for the base shape
// and for each morph target. assimp's PreTransformVertices would bake the node transforms but
// drops the morph targets (assimp 5.2), so the node tree is walked here: a mesh that two nodes
// use is two instances.
#include <assimp/scene.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace lasyn {

// An affine map into the head frame.
struct Placement {
  Eigen::Matrix3f linear = Eigen::Matrix3f::Identity();
  Eigen::Vector3f translation = Eigen::Vector3f::Zero();
  Eigen::Vector3f operator()(const Eigen::Vector3f& p) const { return linear * p + translation; }
  Eigen::Vector3f operator()(const aiVector3D& p) const {
    return (*this)(Eigen::Vector3f(p.x, p.y, p.z));
  }
};

struct MeshInstance {
  const aiMesh* mesh;
  Placement place;  // the file's placement composed with the node's transform
};

// Depth first from the root, each node's meshes in order: for OBJ (one node) the file's
// materials in order of first use, for glTF its primitives in order.
std::vector<MeshInstance> mesh_instances(const aiScene* scene, const Placement& place);

// Per instance, per corner of its mesh: one shape's positions in the head frame.
using CornerPositions = std::vector<std::vector<Eigen::Vector3f>>;

CornerPositions base_corners(const std::vector<MeshInstance>& instances);

struct MorphTarget {
  std::string name;
  CornerPositions corners;
};

// The morph targets by name, in order of first appearance: assimp 5.2 gives a glTF target as
// an aiAnimMesh of absolute positions named from the mesh's extras.targetNames. An instance
// without a target of that name (or whose target carries no positions) keeps its base shape.
std::vector<MorphTarget> morph_targets(const std::vector<MeshInstance>& instances);

}  // namespace lasyn
