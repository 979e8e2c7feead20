#pragma once

// A scene file for the ICT FaceKit head in ../shared/assets/ict-facekit, written at test time:
// the asset (and anything taken from it) stays out of the repository, which only holds how
// lasyn binds it — the material and part maps, and the vertex of the neutral OBJ (0-based, in
// its `v` order) chosen for each marker. Those vertices were picked once: the brow, nose
// bridge, nostril, mouth-corner and chin markers on the iBUG landmark vertices of the kit's
// vertex_indices.json, the lip markers halfway between the outer and inner lip landmarks, the
// rest where the marker template, fitted to the landmarks, meets the face. The scene binds
// each marker by the vertex's position, so it does not depend on the importer's vertex order.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace lasyn::testing_support {

// ../shared/assets/ict-facekit: the neutral head and its expression shapes as OBJ files.
const std::filesystem::path& ict_facekit_assets();

// The kit's expression OBJs besides the blinks, by their file names (jawOpen, mouthClose, ...).
const std::vector<std::string>& ict_facekit_expression_files();

// How the scene brings the head in: the neutral OBJ with the blink OBJs as its closed-eye
// shapes; the same with every expression OBJ as the scene's expressions (the folder style);
// or the glb with all 53 expressions as morph targets.
enum class IctHead { Obj, ObjWithExpressions, Gltf };

// Writes DIR/ict-facekit.json and returns its path, or nothing when the kit is absent.
std::optional<std::filesystem::path> write_ict_facekit_scene(const std::filesystem::path& dir,
                                                             IctHead head = IctHead::Obj);

}  // namespace lasyn::testing_support
