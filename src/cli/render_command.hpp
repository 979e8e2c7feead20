#pragma once

#include <CLI/CLI.hpp>

namespace lasyn {

// `lasyn render --motion M.bvh --audio A.wav [--scene S.json] --out V.mp4 [--width W --height H
// --fps F --spp N --frames A:B --png DIR --exr DIR --neutral FILE]`: renders the avatar of the
// scene performing the motion, with the audio, into an MP4 (see rendering/render_video.hpp).
void add_render_command(CLI::App& app);

}  // namespace lasyn
