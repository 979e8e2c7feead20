#include "render/avatar/scene_avatar.hpp"

#include "render/avatar/mesh_import.hpp"
#include "render/avatar/procedural_head.hpp"

namespace lasyn {

AvatarMesh build_avatar(const SceneAvatar& avatar, const std::string& scene_file) {
  AvatarMesh mesh = avatar.kind == SceneAvatar::Kind::Procedural
                        ? build_procedural_head(avatar.parameters, avatar.seed, scene_file)
                        : import_avatar(avatar, scene_file);
  validate_avatar_mesh(mesh, scene_file);
  return mesh;
}

}  // namespace lasyn
