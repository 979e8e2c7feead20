#include "study/trapping_video.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "render/film/text_label.hpp"
#include "render/video/video_writer.hpp"
#include "study/spoken_text.hpp"

namespace lasyn {
namespace {

// The lines, each centred, on a dark picture, at the largest size at which they all fit.
Image8 instruction_picture(const std::vector<std::string>& lines, int width, int height) {
  Image8 image{width, height,
               std::vector<std::uint8_t>(static_cast<std::size_t>(3 * width * height), 24)};
  TextStyle style{std::max(6, height / 6), true, {255, 230, 120}};
  const auto line_height = [&] { return style.size * 5 / 4; };
  const auto fits = [&] {
    for (const std::string& line : lines) {
      if (text_extent(line, style).width() > width * 9 / 10) return false;
    }
    return line_height() * static_cast<int>(lines.size()) <= height * 9 / 10;
  };
  while (style.size > 6 && !fits()) --style.size;
  int baseline = (height - line_height() * static_cast<int>(lines.size())) / 2 + style.size;
  for (const std::string& line : lines) {
    const PixelBox box = text_extent(line, style);
    draw_text(image, (width - box.width()) / 2 - box.x0, baseline, line, style);
    baseline += line_height();
  }
  return image;
}

VideoOptions video_options(int width, int height, double fps) {
  VideoOptions options;
  options.width = width;
  options.height = height;
  set_frame_rate(options, fps);
  return options;
}

}  // namespace

double write_trapping_video(const std::filesystem::path& file, const StudyDesign& design, int width,
                            int height, double fps) {
  const RatingQuestion& q = design.questions.front();
  const int score = design.trapping.score;
  const std::string label = q.labels[static_cast<std::size_t>(score - q.min)];
  // The picture's font draws ASCII alone (text_label.hpp); a label in another script is spoken
  // but not shown.
  const bool drawable =
      std::all_of(label.begin(), label.end(), [](char c) { return c >= 32 && c < 127; });
  const Audio speech = spoken_text(fmt::format(
      "This is an attention check. Please give this video the score {}, {}, on every question.",
      score, label));
  const Image8 picture =
      instruction_picture({"ATTENTION CHECK", "Please give this video",
                           drawable ? fmt::format("{} - {}", score, label) : std::to_string(score),
                           "on every question"},
                          width, height);
  VideoWriter writer(file, video_options(width, height, fps), speech);
  for (int k = 0; k < writer.frames_expected(); ++k) writer.write_frame(picture);
  writer.finish();
  return speech.duration();
}

}  // namespace lasyn
