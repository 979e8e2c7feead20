#pragma once

// Multi-channel OpenEXR files of a frame's buffers, for compositing.
//
// One scan-line part, ZIP-compressed, data window = display window = the frame, written
// atomically (a temporary file renamed into place when complete). Channels (EXR sorts them by
// name; the usual layer.channel names that Nuke, Blender and OpenImageIO understand):
//   R, G, B                 beauty, linear radiance                 half
//   albedo.R, .G, .B        first-hit albedo, linear                half
//   N.X, N.Y, N.Z           first-hit shading normal, world space   half
//   Z                       depth along the camera axis, cm         float
//   region                  marker region index, -1 off the face    float (exact small integers)
// Half channels saturate at +-65504 rather than overflow to infinity. The background's depth
// is written as kExrBackgroundDepth (1e10 cm, as Blender writes) instead of infinity, which
// many compositing operations (depth blur, depth merge) do not survive.
#include <filesystem>

#include "render/film/frame_buffers.hpp"

namespace lasyn {

inline constexpr float kExrBackgroundDepth = 1e10f;

// Throws Error when the frame is empty, a buffer's size is not width * height, a value is not
// finite (depth: neither positive nor +inf), or the file cannot be written; nothing is left at
// `path` then.
void write_exr(const std::filesystem::path& path, const FrameBuffers& frame);

}  // namespace lasyn
