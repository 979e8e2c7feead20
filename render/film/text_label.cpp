#include "render/film/text_label.hpp"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <system_error>

#include "core/error.hpp"
#include "render/film/one_line.hpp"

namespace lasyn {
namespace {

using film_detail::one_line;

namespace fs = std::filesystem;

void check_image(const Image8& image, const std::string& where) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != 3 * static_cast<std::size_t>(image.width) * image.height)
    throw Error(where, fmt::format("cannot draw into a {}x{} image of {} bytes", image.width,
                                   image.height, image.rgb.size()));
}

void check_request(std::string_view text, const TextStyle& style, const fs::path& font) {
  if (style.size < 1)
    throw Error(font.string(), fmt::format("font size {} px is below 1", style.size));
  for (const char c : text)
    if (!(c == '\n' || (c >= ' ' && c <= '~')))
      throw Error(font.string(), "text '" + std::string(text) +
                                     "' is not printable ASCII, which OpenImageIO 2.4 draws "
                                     "with the wrong glyphs");
}

}  // namespace

fs::path font_file(bool bold, const fs::path& directory) {
  const fs::path font = directory / (bold ? "DejaVuSans-Bold.ttf" : "DejaVuSans.ttf");
  std::error_code ec;
  if (!fs::is_regular_file(font, ec))
    throw Error(font.string(), "font file not found (Debian's fonts-dejavu-core installs it)");
  return font;
}

PixelBox text_extent(std::string_view text, const TextStyle& style) {
  const fs::path font = font_file(style.bold);
  check_request(text, style, font);
  if (text.empty()) return {};
  const OIIO::ROI roi = OIIO::ImageBufAlgo::text_size(text, style.size, font.string());
  if (!roi.defined())
    throw Error(font.string(), "OpenImageIO cannot measure text: " + one_line(OIIO::geterror()));
  return {roi.xbegin, roi.ybegin, roi.xend, roi.yend};
}

void draw_text(Image8& image, int x, int y, std::string_view text, const TextStyle& style) {
  const fs::path font = font_file(style.bold);
  check_request(text, style, font);
  check_image(image, font.string());
  const PixelBox extent = text_extent(text, style);
  if (extent.width() <= 0 || extent.height() <= 0) return;
  // The glyphs' coverage is rendered into a buffer of the text's own extent and composited here,
  // which clips to the picture (OpenImageIO's own clipping asserts on text partly outside).
  OIIO::ImageBuf coverage(
      OIIO::ImageSpec(extent.width(), extent.height(), 1, OIIO::TypeDesc::FLOAT));
  OIIO::ImageBufAlgo::zero(coverage);
  const float full = 1.0f;
  if (!OIIO::ImageBufAlgo::render_text(coverage, -extent.x0, -extent.y0, text, style.size,
                                       font.string(), {&full, 1}))
    throw Error(font.string(), "OpenImageIO cannot draw text: " + one_line(coverage.geterror()));
  const int left = x + extent.x0, top = y + extent.y0;
  const int x0 = std::max(left, 0), x1 = std::min(left + extent.width(), image.width);
  const int y0 = std::max(top, 0), y1 = std::min(top + extent.height(), image.height);
  for (int py = y0; py < y1; ++py)
    for (int px = x0; px < x1; ++px) {
      float a = 0;
      coverage.getpixel(px - left, py - top, &a, 1);
      a = std::clamp(a, 0.0f, 1.0f);
      if (a == 0) continue;
      std::uint8_t* pixel = &image.rgb[3 * (static_cast<std::size_t>(py) * image.width + px)];
      for (int c = 0; c < 3; ++c)
        pixel[c] = static_cast<std::uint8_t>(std::lround(style.colour[c] * a + pixel[c] * (1 - a)));
    }
}

void fill_rectangle(Image8& image, const PixelBox& box, const Colour8& colour, double opacity) {
  check_image(image, "fill_rectangle");
  opacity = std::clamp(opacity, 0.0, 1.0);
  const int x0 = std::max(box.x0, 0), x1 = std::min(box.x1, image.width);
  const int y0 = std::max(box.y0, 0), y1 = std::min(box.y1, image.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* pixel = &image.rgb[3 * (static_cast<std::size_t>(y) * image.width + x)];
      for (int c = 0; c < 3; ++c)
        pixel[c] = static_cast<std::uint8_t>(
            std::lround(colour[c] * opacity + pixel[c] * (1.0 - opacity)));
    }
}

}  // namespace lasyn
