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

namespace lasyn::testing_support {

// ../shared/assets/ict-facekit: the neutral head and its expression shapes as OBJ files.
const std::filesystem::path& ict_facekit_assets();

// Writes DIR/ict-facekit.json and returns its path, or nothing when the kit is absent.
std::optional<std::filesystem::path> write_ict_facekit_scene(const std::filesystem::path& dir);

}  // namespace lasyn::testing_support
