#pragma once

// Helpers shared by the integration tests: temporary directories, running programs, comparing
// trees of files.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/files.hpp"

namespace lasyn::testing_support {

namespace fs = std::filesystem;

// A fresh directory under /tmp, removed at the end of the test. ctest runs tests in parallel
// processes, so the name carries the process id.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() /
              ("lasyn_test_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& child) const { return path_ / child; }

 private:
  fs::path path_;
};

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

// Runs a shell command line, capturing stdout and stderr.
inline RunResult run(const std::string& command) {
  const fs::path err_file =
      fs::temp_directory_path() / ("lasyn_test_stderr_" + std::to_string(::getpid()));
  RunResult result;
  FILE* pipe = ::popen((command + " 2>" + err_file.string()).c_str(), "r");
  if (!pipe) return result;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    result.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (fs::exists(err_file)) result.err = read_file(err_file);
  fs::remove(err_file);
  return result;
}

// Runs a shell command that must succeed: a non-zero exit throws with the command's output.
inline void run_checked(const std::string& command) {
  const RunResult r = run(command);
  if (r.exit_code != 0) {
    throw std::runtime_error(command + " failed (status " + std::to_string(r.exit_code) +
                             "): " + r.out + r.err);
  }
}

// A video's or audio file's sound as ffmpeg decodes it: mono float at 48 kHz.
inline std::vector<float> ffmpeg_audio(const fs::path& file) {
  const fs::path raw = file.string() + ".f32";
  run_checked("ffmpeg -v error -y -i " + file.string() + " -f f32le -ac 1 -ar 48000 " +
              raw.string());
  const std::string bytes = read_file(raw);
  fs::remove(raw);
  std::vector<float> samples(bytes.size() / sizeof(float));
  std::memcpy(samples.data(), bytes.data(), samples.size() * sizeof(float));
  return samples;
}

// What ffprobe reports of a media file: its (last) video and audio streams and the container.
struct Probe {
  nlohmann::json video, audio, format;
  int audio_streams = 0;
};

inline Probe probe(const fs::path& file) {
  const RunResult r = run("ffprobe -v error -show_streams -show_format -of json " + file.string());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  Probe p;
  for (const auto& stream : j["streams"]) {
    if (stream["codec_type"] == "video") p.video = stream;
    if (stream["codec_type"] == "audio") p.audio = stream, ++p.audio_streams;
  }
  p.format = j["format"];
  return p;
}

// A file of native float32 values (what SPTK's tools write), as doubles.
inline std::vector<double> read_floats(const fs::path& path) {
  const std::string bytes = read_file(path);
  std::vector<float> values(bytes.size() / sizeof(float));
  std::memcpy(values.data(), bytes.data(), values.size() * sizeof(float));
  return {values.begin(), values.end()};
}

// Native float32 values, as SPTK's tools read them.
inline void write_float32(const fs::path& path, const std::vector<float>& values) {
  std::string bytes(values.size() * sizeof(float), '\0');
  std::memcpy(bytes.data(), values.data(), bytes.size());
  write_file(path, bytes);
}

// ||ours - theirs|| / ||theirs|| over theirs' samples.
inline double relative_rms(const std::vector<double>& ours, const std::vector<double>& theirs) {
  double difference = 0, energy = 0;
  for (std::size_t n = 0; n < theirs.size(); ++n) {
    difference += (ours[n] - theirs[n]) * (ours[n] - theirs[n]);
    energy += theirs[n] * theirs[n];
  }
  return std::sqrt(difference / energy);
}

// The nearest float pitch period (samples) at or above `period` whose F0, rate / period in
// double, converts back to the same period, so that SPTK's `excite` (reading periods) and lasyn
// (reading F0) start each frame from the same value.
inline float exact_period(double rate, float period) {
  while (rate / (rate / period) != period)
    period = std::nextafter(period, std::numeric_limits<float>::infinity());
  return period;
}

inline std::string lasyn_command(const std::string& arguments) {
  return std::string(LASYN_BINARY) + " " + arguments;
}

// Relative path -> content of every regular file below `root`.
inline std::map<std::string, std::string> tree_contents(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (entry.is_regular_file())
      files[fs::relative(entry.path(), root).string()] = read_file(entry.path());
  }
  return files;
}

// The run failed with exit status 1 and one error line, the last line on stderr (progress and
// warning lines may precede it), holding `message`.
inline void expect_one_line_error(const RunResult& r, const std::string& message) {
  EXPECT_EQ(r.exit_code, 1);
  const std::size_t start = r.err.rfind("lasyn: error: ");
  ASSERT_NE(start, std::string::npos) << r.err;
  EXPECT_TRUE(start == 0 || r.err[start - 1] == '\n') << r.err;
  const std::string line = r.err.substr(start);
  EXPECT_THAT(line, ::testing::HasSubstr(message));
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.find("lasyn: error: "), start) << "more than one error line: " << r.err;
}

// A directory of expensive test inputs (a trained corpus, a whole run), made by `make` once per
// build of lasyn and shared by the test processes ctest runs, in parallel: a lock serialises
// the making, and a new lasyn binary makes it again. Tests only read it.
inline fs::path shared_fixture(const std::string& name,
                               const std::function<void(const fs::path&)>& make) {
  const fs::path dir = fs::path(LASYN_BINARY).parent_path() / "test-fixtures" / name;
  fs::create_directories(dir.parent_path());
  const int lock = ::open((dir.string() + ".lock").c_str(), O_CREAT | O_RDWR, 0644);
  if (lock < 0 || ::flock(lock, LOCK_EX) != 0)
    throw std::runtime_error("cannot lock " + dir.string() + ".lock");
  const std::string build =
      std::to_string(fs::last_write_time(LASYN_BINARY).time_since_epoch().count());
  try {
    if (!fs::exists(dir / "made") || read_file(dir / "made") != build) {
      fs::remove_all(dir);
      fs::create_directories(dir);
      make(dir);
      write_file(dir / "made", build);
    }
  } catch (...) {
    ::close(lock);
    throw;
  }
  ::close(lock);  // releases the lock
  return dir;
}

}  // namespace lasyn::testing_support
