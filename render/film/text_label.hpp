#pragma once

// Text drawn into 8-bit sRGB pictures, for labels on comparison grids and contact sheets.
//
// Glyphs are rasterised by OpenImageIO (FreeType underneath) from DejaVu Sans, regular or bold,
// as Debian's fonts-dejavu-core installs it, named by full path so that no font search can pick
// another face on another machine. Text is printable ASCII and may hold several lines ('\n'):
// OpenImageIO 2.4 decodes multi-byte UTF-8 wrongly (U+00B7, the middle dot, comes out as "7"),
// so other bytes are refused rather than drawn as the wrong glyphs. Coverage is
// composited over the picture in code values: ink = colour * coverage + picture * (1 -
// coverage), so a fully covered pixel holds exactly the colour asked for.
// Positions are in pixels from the picture's top-left corner; a text's origin is the left end of
// its first line's baseline, and its extent is given relative to that origin, so a label can be
// measured first and placed after. Drawing is clipped to the picture.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "render/film/frame_buffers.hpp"

namespace lasyn {

using Colour8 = std::array<std::uint8_t, 3>;  // sRGB code values

struct TextStyle {
  int size = 16;  // nominal height of the font in pixels (FreeType's pixel size)
  bool bold = false;
  Colour8 colour{255, 255, 255};
};

// A rectangle of pixels, x0 <= x < x1 and y0 <= y < y1.
struct PixelBox {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
};

// DIRECTORY/DejaVuSans.ttf or DIRECTORY/DejaVuSans-Bold.ttf, by default in Debian's
// /usr/share/fonts/truetype/dejavu. Throws Error naming the font file when it is not there
// (install fonts-dejavu-core).
std::filesystem::path font_file(
    bool bold, const std::filesystem::path& directory = "/usr/share/fonts/truetype/dejavu");

// The box that the text's ink may occupy, relative to its origin (y0 < 0 above the baseline).
// Throws Error naming the font for a missing font, a size below 1 or text that is not ASCII.
PixelBox text_extent(std::string_view text, const TextStyle& style);

// Draws the text with its origin at (x, y). Throws Error as text_extent does, or when the
// image's buffer does not hold 3 * width * height bytes.
void draw_text(Image8& image, int x, int y, std::string_view text, const TextStyle& style);

// Fills the box (clipped to the image) with the colour at the given opacity, 0 (no change) to 1
// (opaque): pixel = colour * opacity + pixel * (1 - opacity), rounded to the nearest code value.
void fill_rectangle(Image8& image, const PixelBox& box, const Colour8& colour,
                    double opacity = 1.0);

}  // namespace lasyn
