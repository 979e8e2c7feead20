// PNG files through OpenImageIO, checked with FFmpeg as the independent reader and writer.
#include "render/film/png_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/rng.hpp"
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

Image8 noise_image(int width, int height, std::uint64_t seed) {
  Rng rng(seed);
  Image8 image{width, height, std::vector<std::uint8_t>(3 * width * height)};
  for (std::uint8_t& v : image.rgb) v = static_cast<std::uint8_t>(rng.integer(0, 255));
  return image;
}

TEST(PngFile, RoundTripsBitExactly) {
  const ScratchDir dir("png");
  const Image8 image = noise_image(37, 23, 1);
  write_png(dir / "a.png", image);
  const Image8 back = read_png(dir / "a.png");
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_EQ(back.rgb, image.rgb);
  EXPECT_EQ(dir.entries(), 1u);  // no temporary left beside it
}

TEST(PngFile, FfmpegReadsWhatWeWrite) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  const ScratchDir dir("png");
  const Image8 image = noise_image(41, 17, 2);
  const fs::path file = dir / "b.png";
  write_png(file, image);
  EXPECT_EQ(
      run_checked(
          "ffprobe -v error -show_entries stream=codec_name,width,height,pix_fmt -of csv=p=0 " +
          file.string()),
      "png,41,17,rgb24\n");
  const std::string raw =
      run_checked("ffmpeg -v error -i " + file.string() + " -f rawvideo -pix_fmt rgb24 -");
  EXPECT_EQ(raw, std::string(image.rgb.begin(), image.rgb.end()));
}

TEST(PngFile, ReadsWhatFfmpegWrites) {
  if (oracle_missing(missing_programs({"ffmpeg", "ffprobe"}))) return;
  const ScratchDir dir("png");
  const Image8 image = noise_image(19, 11, 3);
  write_file(dir / "c.rgb", std::string(image.rgb.begin(), image.rgb.end()));
  const std::string to_png =
      "ffmpeg -v error -f rawvideo -pix_fmt rgb24 -s 19x11 -i " + (dir / "c.rgb").string();
  run_checked(to_png + " " + (dir / "c.png").string());
  EXPECT_EQ(read_png(dir / "c.png").rgb, image.rgb);
  // Grey comes back as three equal channels.
  run_checked(to_png + " -pix_fmt gray " + (dir / "grey.png").string());
  const Image8 grey = read_png(dir / "grey.png");
  ASSERT_EQ(grey.rgb.size(), image.rgb.size());
  for (std::size_t i = 0; i < grey.rgb.size(); i += 3) {
    EXPECT_EQ(grey.rgb[i], grey.rgb[i + 1]);
    EXPECT_EQ(grey.rgb[i], grey.rgb[i + 2]);
  }
}

TEST(PngFile, BadImagesAndPathsGiveErrorsNamingTheFile) {
  const ScratchDir dir("png");
  Image8 torn = noise_image(8, 8, 4);
  torn.rgb.pop_back();
  EXPECT_THAT(error_of([&] { write_png(dir / "torn.png", torn); }),
              HasSubstr("torn.png: a 8x8 image holds 191 bytes"));
  EXPECT_THROW(write_png(dir / "empty.png", Image8{}), Error);
  write_file(dir / "plain", "not a directory");
  EXPECT_THAT(error_of([&] { write_png(dir / "plain" / "x.png", noise_image(4, 4, 5)); }),
              HasSubstr("plain/x.png"));
  fs::create_directories(dir / "taken.png");  // a directory where the file should go
  EXPECT_THAT(error_of([&] { write_png(dir / "taken.png", noise_image(4, 4, 6)); }),
              HasSubstr("taken.png"));
  EXPECT_EQ(dir.entries(), 2u);  // plain and taken.png: nothing was left behind
}

TEST(PngFile, ReadingMissingOrForeignFilesFails) {
  const ScratchDir dir("png");
  EXPECT_THAT(error_of([&] { read_png(dir / "missing.png"); }), HasSubstr("missing.png: "));
  write_file(dir / "text.png", "hello, not a picture\n");
  EXPECT_THAT(error_of([&] { read_png(dir / "text.png"); }), HasSubstr("text.png: "));
  write_file(dir / "grey.pgm", std::string("P5\n2 2\n255\n") + std::string(4, '\x80'));
  EXPECT_THAT(error_of([&] { read_png(dir / "grey.pgm"); }), HasSubstr("not a PNG"));
  const std::string message = error_of([&] { read_png(dir / "text.png"); });
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

}  // namespace
}  // namespace lasyn
