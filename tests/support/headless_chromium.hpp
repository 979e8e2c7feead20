#pragma once

// Debian's headless Chromium as the tests drive it to look at lasyn's pages (report.html of a
// run and of a study's analysis): the command line, the load check the pages record in
// <html>'s attributes, and a screenshot's ink.
#include <cstddef>
#include <filesystem>
#include <string>

namespace lasyn::testing_support {

constexpr const char* kChromium = "/usr/bin/chromium";
constexpr int kChromiumSeconds = 180;  // a cold start in a container can take a while

// The command running chromium headless on its own profile directory with `arguments`
// (--dump-dom URL, --screenshot=FILE URL, ...), stopped after kChromiumSeconds.
std::string chromium_command(const std::filesystem::path& profile, const std::string& arguments);

// The value of attribute `name` on the page's <html> element, "(absent)" when it has none.
std::string root_attribute(const std::string& html, const std::string& name);

// Chromium's output on a failure, cut to what helps.
std::string output_tail(const std::string& text);

// How much of a screenshot (PNG) is drawn on: the fraction of pixels darker than light grey,
// and the number of distinct colours.
struct ScreenshotInk {
  int width = 0, height = 0;
  double inked = 0;
  std::size_t colours = 0;
};
ScreenshotInk screenshot_ink(const std::filesystem::path& png);

}  // namespace lasyn::testing_support
