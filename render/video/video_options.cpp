#include "render/video/video_options.hpp"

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

void check_video_options(const VideoOptions& s, const std::filesystem::path& path) {
  const std::string file = path.string();
  if (s.width <= 0 || s.height <= 0 || s.width > 16384 || s.height > 16384)
    throw Error(file, "video size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                          " is not within 2x2 .. 16384x16384");
  if (s.width % 2 != 0 || s.height % 2 != 0)
    throw Error(file, "video size " + std::to_string(s.width) + "x" + std::to_string(s.height) +
                          ": width and height must be even (yuv420p halves both for colour)");
  if (s.fps_numerator <= 0 || s.fps_denominator <= 0)
    throw Error(file, "frame rate " + std::to_string(s.fps_numerator) + "/" +
                          std::to_string(s.fps_denominator) + " is not positive");
  if (s.crf < 0 || s.crf > 51)
    throw Error(file, "CRF " + std::to_string(s.crf) + " is not within 0 .. 51");
  if (std::find(kPresets.begin(), kPresets.end(), s.preset) == kPresets.end())
    throw Error(file, "unknown libx264 preset '" + s.preset + "' (ultrafast .. placebo)");
  if (s.audio_bitrate < 8000 || s.audio_bitrate > 288000)
    throw Error(file, "audio bitrate " + std::to_string(s.audio_bitrate) +
                          " b/s is not within 8000 .. 288000");
}

int frames_for(double seconds, const VideoOptions& settings) {
  if (settings.fps_numerator <= 0 || settings.fps_denominator <= 0)
    throw Error("frame rate " + std::to_string(settings.fps_numerator) + "/" +
                std::to_string(settings.fps_denominator) + " is not positive");
  if (!std::isfinite(seconds) || seconds < 0)
    throw Error("video duration " + std::to_string(seconds) + " s is not a finite length");
  const double frames =
      std::ceil(seconds * settings.fps_numerator / settings.fps_denominator - 1e-9);
  if (frames > INT_MAX)
    throw Error("video of " + std::to_string(seconds) + " s has too many frames");
  return std::max(0, static_cast<int>(frames));
}

}  // namespace lasyn
