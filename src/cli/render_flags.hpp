#pragma once

#include <CLI/CLI.hpp>

#include "rendering/scene_setup.hpp"

namespace lasyn {

// --width, --height, --fps and --spp: the overrides of a scene's render settings that
// `lasyn render` and `lasyn stimuli` share.
void add_render_overrides(CLI::App& command, RenderOverrides& overrides);

}  // namespace lasyn
