#include "render/avatar/mesh_instances.hpp"

#include <map>

namespace lasyn {
namespace {

Placement compose(const Placement& outer, const aiMatrix4x4& m) {
  Eigen::Matrix3f linear;
  linear << m.a1, m.a2, m.a3, m.b1, m.b2, m.b3, m.c1, m.c2, m.c3;
  return {outer.linear * linear,
          outer.linear * Eigen::Vector3f(m.a4, m.b4, m.c4) + outer.translation};
}

void walk(const aiScene* scene, const aiNode* node, const Placement& parent,
          std::vector<MeshInstance>& instances) {
  const Placement place = compose(parent, node->mTransformation);
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    instances.push_back({scene->mMeshes[node->mMeshes[k]], place});
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) {
    walk(scene, node->mChildren[c], place, instances);
  }
}

}  // namespace

std::vector<MeshInstance> mesh_instances(const aiScene* scene, const Placement& place) {
  std::vector<MeshInstance> instances;
  if (scene->mRootNode != nullptr) walk(scene, scene->mRootNode, place, instances);
  return instances;
}

CornerPositions base_corners(const std::vector<MeshInstance>& instances) {
  CornerPositions corners(instances.size());
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const aiMesh* mesh = instances[i].mesh;
    for (unsigned k = 0; k < mesh->mNumVertices; ++k) {
      corners[i].push_back(instances[i].place(mesh->mVertices[k]));
    }
  }
  return corners;
}

std::vector<MorphTarget> morph_targets(const std::vector<MeshInstance>& instances) {
  const CornerPositions base = base_corners(instances);
  std::vector<MorphTarget> targets;
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < instances.size(); ++i) {
    const aiMesh* mesh = instances[i].mesh;
    for (unsigned a = 0; a < mesh->mNumAnimMeshes; ++a) {
      const aiAnimMesh* target = mesh->mAnimMeshes[a];
      const auto [found, added] = index.try_emplace(target->mName.C_Str(), targets.size());
      if (added) targets.push_back({target->mName.C_Str(), base});
      if (target->mVertices == nullptr || target->mNumVertices != mesh->mNumVertices) continue;
      std::vector<Eigen::Vector3f>& corners = targets[found->second].corners[i];
      for (unsigned k = 0; k < mesh->mNumVertices; ++k) {
        corners[k] = instances[i].place(target->mVertices[k]);
      }
    }
  }
  return targets;
}

}  // namespace lasyn
