#include "render/film/text_label.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.hpp"

namespace lasyn {
namespace {

Image8 black(int width, int height) {
  return Image8{width, height, std::vector<std::uint8_t>(3u * width * height, 0)};
}

// The box of pixels that are not black.
PixelBox ink_box(const Image8& image) {
  PixelBox box{image.width, image.height, 0, 0};
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const std::uint8_t* p = &image.rgb[3u * (y * image.width + x)];
      if (p[0] || p[1] || p[2]) {
        box.x0 = std::min(box.x0, x), box.y0 = std::min(box.y0, y);
        box.x1 = std::max(box.x1, x + 1), box.y1 = std::max(box.y1, y + 1);
      }
    }
  return box;
}

TEST(TextLabel, InkStaysInsideTheMeasuredBox) {
  for (const bool bold : {false, true}) {
    const TextStyle style{.size = 20, .bold = bold};
    const std::string text = "C2  original motion, synthesized audio (Qgjy|)";
    const PixelBox extent = text_extent(text, style);
    EXPECT_LT(extent.y0, 0);  // ascenders above the baseline
    EXPECT_GT(extent.y1, 0);  // descenders below
    Image8 image = black(extent.width() + 40, 60);
    const int x = 20, y = 35;
    draw_text(image, x, y, text, style);
    const PixelBox ink = ink_box(image);
    ASSERT_LT(ink.x0, ink.x1) << "no ink";
    EXPECT_GE(ink.x0, x + extent.x0);
    EXPECT_LE(ink.x1, x + extent.x1);
    EXPECT_GE(ink.y0, y + extent.y0);
    EXPECT_LE(ink.y1, y + extent.y1);
    // ... and fills most of it: the measure is not loose by more than a couple of pixels.
    EXPECT_LE(ink.x0 - (x + extent.x0), 3);
    EXPECT_LE(x + extent.x1 - ink.x1, 3);
    EXPECT_LE(ink.y0 - (y + extent.y0), 3);
    EXPECT_LE(y + extent.y1 - ink.y1, 3);
  }
}

TEST(TextLabel, LongerTextIsWiderAndBiggerTextTaller) {
  const TextStyle small{.size = 12}, big{.size = 24};
  EXPECT_GT(text_extent("C1 original", small).width(), text_extent("C1", small).width());
  EXPECT_GT(text_extent("C1", big).height(), text_extent("C1", small).height() * 3 / 2);
  EXPECT_GT(text_extent("C1", big).width(), text_extent("C1", small).width() * 3 / 2);
  EXPECT_GE(text_extent("C1", TextStyle{.size = 12, .bold = true}).width(),
            text_extent("C1", small).width());
  const PixelBox two_lines = text_extent("C1\nC2", small);
  EXPECT_GT(two_lines.height(), text_extent("C1", small).height() * 3 / 2);
  EXPECT_EQ(text_extent("", small).width(), 0);
}

TEST(TextLabel, SolidStrokesHoldTheColourAsked) {
  const TextStyle style{.size = 40, .bold = true, .colour = {250, 200, 30}};
  Image8 image = black(120, 60);
  draw_text(image, 10, 45, "HI", style);
  int solid = 0;
  for (std::size_t i = 0; i < image.rgb.size(); i += 3) {
    const int r = image.rgb[i], g = image.rgb[i + 1], b = image.rgb[i + 2];
    if (r == 0 && g == 0 && b == 0) continue;
    // Over black, every inked pixel is the colour scaled by its coverage.
    EXPECT_NEAR(g * 250.0 / 200.0, r, 2.0);
    EXPECT_NEAR(b * 250.0 / 30.0, r, 10.0);
    if (r == 250 && g == 200 && b == 30) ++solid;
  }
  EXPECT_GT(solid, 200);  // the strokes' insides are fully covered
}

TEST(TextLabel, TextIsClippedAndEmptyImagesRefused) {
  Image8 image = black(40, 20);
  draw_text(image, -30, 50, "clipped away", TextStyle{});
  draw_text(image, 30, 15, "partly outside", TextStyle{});
  EXPECT_LT(ink_box(image).x0, 40);
  Image8 empty;
  EXPECT_THROW(draw_text(empty, 0, 0, "x", TextStyle{}), Error);
  EXPECT_THROW(text_extent("x", TextStyle{.size = 0}), Error);
  // OpenImageIO 2.4 would draw U+00B7 as "7": refused.
  EXPECT_THAT([] { text_extent("a \xc2\xb7 b", TextStyle{}); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr("not printable ASCII")));
  EXPECT_THAT(font_file(false).string(), ::testing::EndsWith("DejaVuSans.ttf"));
  EXPECT_THAT(font_file(true).string(), ::testing::EndsWith("DejaVuSans-Bold.ttf"));
  EXPECT_THAT([] { font_file(true, "/nonexistent/fonts"); },
              ::testing::ThrowsMessage<Error>(::testing::HasSubstr(
                  "/nonexistent/fonts/DejaVuSans-Bold.ttf: font file not found")));
}

TEST(TextLabel, TranslucentRectangleBlendsAndClips) {
  Image8 image{4, 2, std::vector<std::uint8_t>(24, 100)};
  fill_rectangle(image, PixelBox{1, 0, 10, 1}, {0, 0, 200}, 0.25);
  EXPECT_EQ(image.rgb[0], 100);           // (0, 0) outside
  EXPECT_EQ(image.rgb[3], 75);            // 0 * 0.25 + 100 * 0.75
  EXPECT_EQ(image.rgb[5], 125);           // 200 * 0.25 + 100 * 0.75
  EXPECT_EQ(image.rgb[3u * 4 + 3], 100);  // second row untouched
  fill_rectangle(image, PixelBox{-5, -5, 50, 50}, {7, 8, 9});
  for (std::size_t i = 0; i < image.rgb.size(); i += 3) EXPECT_EQ(image.rgb[i + 2], 9);
}

}  // namespace
}  // namespace lasyn
