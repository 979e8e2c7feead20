#pragma once

#include <string>

#include "formats/scene_file.hpp"
#include "render/avatar/avatar_mesh.hpp"

namespace lasyn {

// The avatar a scene asks for: the procedural head built from its parameters, or a mesh file
// imported with its marker binding. `scene_file` names the scene in errors.
AvatarMesh build_avatar(const SceneAvatar& avatar, const std::string& scene_file);

}  // namespace lasyn
