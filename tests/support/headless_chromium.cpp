#include "tests/support/headless_chromium.hpp"

#include <set>

#include "render/film/png_file.hpp"

namespace lasyn::testing_support {

std::string chromium_command(const std::filesystem::path& profile, const std::string& arguments) {
  return "timeout " + std::to_string(kChromiumSeconds) + " " + kChromium +
         " --headless --no-sandbox --disable-gpu --no-first-run --disable-extensions "
         "--user-data-dir=" +
         profile.string() + " " + arguments;
}

std::string root_attribute(const std::string& html, const std::string& name) {
  const std::size_t open = html.find("<html");
  if (open == std::string::npos) return "(absent)";
  const std::size_t close = html.find('>', open);
  const std::string tag = html.substr(open, close - open);
  const std::size_t at = tag.find(" " + name + "=\"");
  if (at == std::string::npos) return "(absent)";
  const std::size_t begin = at + name.size() + 3;
  return tag.substr(begin, tag.find('"', begin) - begin);
}

std::string output_tail(const std::string& text) {
  return text.size() > 2000 ? text.substr(text.size() - 2000) : text;
}

ScreenshotInk screenshot_ink(const std::filesystem::path& png) {
  const Image8 image = read_png(png);
  std::size_t inked = 0;
  std::set<int> colours;
  for (std::size_t p = 0; p + 2 < image.rgb.size(); p += 3) {
    const int r = image.rgb[p], g = image.rgb[p + 1], b = image.rgb[p + 2];
    if (r + g + b < 600) ++inked;
    colours.insert(r << 16 | g << 8 | b);
  }
  return {image.width, image.height, double(inked) / (double(image.width) * image.height),
          colours.size()};
}

}  // namespace lasyn::testing_support
