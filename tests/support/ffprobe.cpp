#include "tests/support/ffprobe.hpp"

#include "tests/support/command.hpp"

namespace lasyn::testing_support {

nlohmann::json ffprobe_json(const std::filesystem::path& file, const std::string& options) {
  return nlohmann::json::parse(
      run_checked("ffprobe -v error " + options + " -of json " + shell_quoted(file.string())));
}

MediaProbe probe_media(const std::filesystem::path& file) {
  const nlohmann::json j = ffprobe_json(file, "-show_streams -show_format");
  MediaProbe p;
  for (const auto& stream : j["streams"]) {
    if (stream["codec_type"] == "video") p.video = stream;
    if (stream["codec_type"] == "audio") p.audio = stream, ++p.audio_streams;
  }
  p.format = j["format"];
  return p;
}

}  // namespace lasyn::testing_support
