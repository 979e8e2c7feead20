#pragma once

// PNG files of 8-bit sRGB pictures, through OpenImageIO.
//
// write_png writes an 8-bit RGB PNG (no alpha) atomically: a temporary file next to `path` is
// renamed into place only when complete, so `path` is never left half-written. read_png reads
// any PNG OpenImageIO decodes, converted to 8 bits per channel: grey is replicated to R, G and
// B, alpha is dropped. Errors name the file and carry OpenImageIO's message on one line.
#include <filesystem>
#include <string>

#include "render/film/frame_buffers.hpp"

namespace lasyn {

// Throws Error when the image is empty or its buffer does not hold 3 * width * height bytes, or
// the file cannot be written.
void write_png(const std::filesystem::path& path, const Image8& image);

// The PNG file write_png would write, as bytes in memory (for data: URIs in reports). Throws
// Error, naming `what`, on the same grounds as write_png.
std::string encode_png(const Image8& image, const std::string& what);

// Throws Error when the file is missing, is not a PNG or cannot be decoded.
Image8 read_png(const std::filesystem::path& path);

}  // namespace lasyn
