// Multi-channel EXR files, read back with OpenImageIO (a reader independent of the OpenEXR calls
// that wrote them) channel by channel, and probed by FFmpeg.
#include "render/film/exr_file.hpp"

#include <OpenImageIO/imageio.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "tests/support/command.hpp"
#include "tests/support/error_text.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing_support::error_of;
using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::run_checked;
using testing_support::ScratchDir;

// A 7x5 frame whose every value is distinct and follows from the pixel's position; the top row
// is background.
FrameBuffers make_frame() {
  FrameBuffers f(7, 5);
  for (int y = 1; y < f.height; ++y) {
    for (int x = 0; x < f.width; ++x) {
      const std::size_t i = f.index(x, y);
      f.beauty[i] = {0.1f * x + 0.01f * y, 2.5f * y, 100.0f + x};
      f.albedo[i] = {0.05f * x, 0.2f * y, 0.9f};
      f.normal[i] = Eigen::Vector3f(x - 3.0f, y - 2.0f, 4.0f).normalized();
      f.depth[i] = 40.0f + 0.37f * x + 1.11f * y;
      f.region[i] = static_cast<std::int8_t>(x == 0 ? -1 : (x + y) % 13);
    }
  }
  f.beauty[f.index(6, 4)].x() = 1e6f;  // beyond half's range
  return f;
}

struct ReadBack {
  int width = 0, height = 0;
  std::map<std::string, std::vector<float>> planes;  // by channel name
  std::map<std::string, OIIO::TypeDesc> types;
  std::string compression;
};

ReadBack read_with_oiio(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw std::runtime_error(OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  ReadBack r{spec.width, spec.height, {}, {}, spec.get_string_attribute("compression")};
  const int n = spec.nchannels;
  std::vector<float> pixels(static_cast<std::size_t>(spec.width) * spec.height * n);
  if (!in->read_image(0, 0, 0, n, OIIO::TypeDesc::FLOAT, pixels.data()))
    throw std::runtime_error(in->geterror());
  for (int c = 0; c < n; ++c) {
    const std::string& name = spec.channelnames[c];
    r.types[name] = spec.channelformat(c);
    for (std::size_t i = 0; i < pixels.size() / n; ++i) r.planes[name].push_back(pixels[i * n + c]);
  }
  return r;
}

// Half keeps 11 significant bits.
void expect_half_of(float got, float want, const std::string& what) {
  EXPECT_NEAR(got, want, std::abs(want) * 0x1p-11f + 1e-7f) << what;
}

TEST(ExrFile, OpenImageIoReadsEveryChannelBack) {
  const ScratchDir dir("exr");
  const FrameBuffers f = make_frame();
  const fs::path file = dir / "frame.exr";
  write_exr(file, f);
  EXPECT_EQ(dir.entries(), 1u);
  const ReadBack r = read_with_oiio(file);
  EXPECT_EQ(r.width, 7);
  EXPECT_EQ(r.height, 5);
  EXPECT_EQ(r.compression, "zip");
  std::vector<std::string> names;
  for (const auto& [name, plane] : r.planes) names.push_back(name);
  EXPECT_THAT(names,
              ::testing::UnorderedElementsAre("R", "G", "B", "albedo.R", "albedo.G", "albedo.B",
                                              "N.X", "N.Y", "N.Z", "Z", "region"));
  for (const char* name : {"R", "G", "B", "albedo.R", "N.Z"})
    EXPECT_EQ(r.types.at(name), OIIO::TypeDesc::HALF) << name;
  EXPECT_EQ(r.types.at("Z"), OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(r.types.at("region"), OIIO::TypeDesc::FLOAT);

  const char* rgb[3] = {"R", "G", "B"};
  const char* albedo[3] = {"albedo.R", "albedo.G", "albedo.B"};
  const char* normal[3] = {"N.X", "N.Y", "N.Z"};
  for (std::size_t i = 0; i < f.pixels(); ++i) {
    const std::string at = " at pixel " + std::to_string(i);
    for (int c = 0; c < 3; ++c) {
      if (i != f.index(6, 4) || c != 0)
        expect_half_of(r.planes.at(rgb[c])[i], f.beauty[i][c], rgb[c] + at);
      expect_half_of(r.planes.at(albedo[c])[i], f.albedo[i][c], albedo[c] + at);
      expect_half_of(r.planes.at(normal[c])[i], f.normal[i][c], normal[c] + at);
    }
    const float z = std::isinf(f.depth[i]) ? 1e10f : f.depth[i];
    EXPECT_EQ(r.planes.at("Z")[i], z) << at;
    EXPECT_EQ(r.planes.at("region")[i], f.region[i]) << at;
  }
  EXPECT_EQ(r.planes.at("R")[f.index(6, 4)], 65504.0f);  // saturated, not infinite
  EXPECT_EQ(r.planes.at("Z")[f.index(3, 0)], kExrBackgroundDepth);
  EXPECT_EQ(r.planes.at("region")[f.index(0, 2)], -1.0f);
}

// FFmpeg's EXR decoder takes R, G and B from among the other channels.
TEST(ExrFile, FfmpegDecodesTheBeauty) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  const ScratchDir dir("exr");
  const fs::path file = dir / "frame.exr";
  const FrameBuffers f = make_frame();
  write_exr(file, f);
  EXPECT_EQ(
      run_checked("ffprobe -v error -show_entries stream=codec_name,width,height -of csv=p=0 " +
                  file.string()),
      "exr,7,5\n");
  const std::string raw =
      run_checked("ffmpeg -v error -i " + file.string() + " -f rawvideo -pix_fmt gbrpf32le -");
  ASSERT_EQ(raw.size(), 3 * f.pixels() * sizeof(float));
  std::vector<float> planes(3 * f.pixels());  // G, B, R planes
  std::memcpy(planes.data(), raw.data(), raw.size());
  for (std::size_t i = 0; i < f.pixels(); ++i) {
    const float red = i == f.index(6, 4) ? 65504.0f : f.beauty[i].x();
    expect_half_of(planes[2 * f.pixels() + i], red, "R at " + std::to_string(i));
    expect_half_of(planes[i], f.beauty[i].y(), "G at " + std::to_string(i));
    expect_half_of(planes[f.pixels() + i], f.beauty[i].z(), "B at " + std::to_string(i));
  }
}

TEST(ExrFile, BadFramesAndPathsGiveErrorsAndLeaveNothing) {
  const ScratchDir dir("exr");
  FrameBuffers short_region = make_frame();
  short_region.region.pop_back();
  EXPECT_THAT(error_of([&] { write_exr(dir / "a.exr", short_region); }),
              HasSubstr("a.exr: region buffer holds 34 pixels, the frame 35"));
  FrameBuffers nan_normal = make_frame();
  nan_normal.normal[9].y() = std::nanf("");
  EXPECT_THAT(error_of([&] { write_exr(dir / "b.exr", nan_normal); }),
              HasSubstr("b.exr: pixel (2, 1) is not finite"));
  FrameBuffers negative_depth = make_frame();
  negative_depth.depth[20] = -1;
  EXPECT_THAT(error_of([&] { write_exr(dir / "c.exr", negative_depth); }),
              HasSubstr("c.exr: depth at pixel (6, 2)"));
  EXPECT_THROW(write_exr(dir / "d.exr", FrameBuffers{}), Error);
  fs::create_directories(dir / "taken.exr");
  const std::string message = error_of([&] { write_exr(dir / "taken.exr", make_frame()); });
  EXPECT_THAT(message, HasSubstr("taken.exr: "));
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_EQ(dir.entries(), 1u);  // only the directory in the way
  EXPECT_TRUE(fs::is_empty(dir / "taken.exr"));
}

}  // namespace
}  // namespace lasyn
