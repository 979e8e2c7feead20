#include "render/video/video_options.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>

#include "core/error.hpp"

namespace lasyn {
namespace {

constexpr std::array<const char*, 10> kPresets = {"ultrafast", "superfast", "veryfast", "faster",
                                                  "fast",      "medium",    "slow",     "slower",
                                                  "veryslow",  "placebo"};

}  // namespace

void set_frame_rate(VideoOptions& settings, double fps) {
  settings.fps_denominator = fps == std::round(fps) ? 1 : 1001;
  settings.fps_numerator = static_cast<int>(std::lround(fps * settings.fps_denominator));
}

void check_video_options(const VideoOptions& s, const std::filesystem::path& path) {
  const std::string file = path.string();
  if (s.width <= 0 || s.height <= 0 || s.width > 16384 || s.height > 16384)
    throw Error(
        file, fmt::format("video size {}x{} is not within 2x2 .. 16384x16384", s.width, s.height));
  if (s.width % 2 != 0 || s.height % 2 != 0)
    throw Error(
        file,
        fmt::format(
            "video size {}x{}: width and height must be even (yuv420p halves both for colour)",
            s.width, s.height));
  if (s.fps_numerator <= 0 || s.fps_denominator <= 0)
    throw Error(
        file, fmt::format("frame rate {}/{} is not positive", s.fps_numerator, s.fps_denominator));
  if (s.crf < 0 || s.crf > 51)
    throw Error(file, fmt::format("CRF {} is not within 0 .. 51", s.crf));
  if (std::find(kPresets.begin(), kPresets.end(), s.preset) == kPresets.end())
    throw Error(file, "unknown libx264 preset '" + s.preset + "' (ultrafast .. placebo)");
  if (s.audio_bitrate < 8000 || s.audio_bitrate > 288000)
    throw Error(file,
                fmt::format("audio bitrate {} b/s is not within 8000 .. 288000", s.audio_bitrate));
}

int frames_for(double seconds, const VideoOptions& settings) {
  if (settings.fps_numerator <= 0 || settings.fps_denominator <= 0)
    throw Error(fmt::format("frame rate {}/{} is not positive", settings.fps_numerator,
                            settings.fps_denominator));
  if (!std::isfinite(seconds) || seconds < 0)
    throw Error(fmt::format("video duration {:f} s is not a finite length", seconds));
  const double frames =
      std::ceil(seconds * settings.fps_numerator / settings.fps_denominator - 1e-9);
  if (frames > INT_MAX) throw Error(fmt::format("video of {:f} s has too many frames", seconds));
  return std::max(0, static_cast<int>(frames));
}

}  // namespace lasyn
