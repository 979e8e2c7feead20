#pragma once

// ffprobe as the independent reader of the media files lasyn writes.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace lasyn::testing_support {

// What ffprobe reports of a media file: its (last) video and audio streams and the container.
struct MediaProbe {
  nlohmann::json video, audio, format;
  int audio_streams = 0;
};

MediaProbe probe_media(const std::filesystem::path& file);

// ffprobe's JSON (-of json) for `options` (e.g. "-show_entries frame=pts_time").
nlohmann::json ffprobe_json(const std::filesystem::path& file, const std::string& options);

}  // namespace lasyn::testing_support
