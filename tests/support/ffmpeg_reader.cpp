#include "tests/support/ffmpeg_reader.hpp"

#include <cstring>
#include <sstream>

#include "tests/support/command.hpp"

namespace lasyn::testing_support {
namespace {

std::string input(const std::filesystem::path& file) {
  return "ffmpeg -v error -i " + shell_quoted(file.string());
}

}  // namespace

std::vector<float> ffmpeg_audio(const std::filesystem::path& file, std::optional<int> rate) {
  const std::string resample = rate ? " -ar " + std::to_string(*rate) : "";
  const std::string bytes = run_checked(input(file) + " -f f32le -ac 1" + resample + " -");
  std::vector<float> samples(bytes.size() / sizeof(float));
  std::memcpy(samples.data(), bytes.data(), samples.size() * sizeof(float));
  return samples;
}

std::string ffmpeg_pictures(const std::filesystem::path& file, const std::string& pix_fmt) {
  return run_checked(input(file) + " -fps_mode passthrough -f rawvideo -pix_fmt " + pix_fmt + " -");
}

std::string ffmpeg_packet_hashes(const std::filesystem::path& file, const std::string& stream) {
  std::istringstream lines(
      run_checked(input(file) + " -map 0:" + stream + " -c copy -f framemd5 -"));
  std::string packets;
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line[0] != '#') packets += line + "\n";
  }
  return packets;
}

}  // namespace lasyn::testing_support
