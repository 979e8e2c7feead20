#include "stimuli/comparison_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <system_error>
#include <vector>

#include "core/error.hpp"
#include "formats/audio_file.hpp"
#include "render/film/png_file.hpp"
#include "render/film/text_label.hpp"
#include "render/video/audio_resample.hpp"
#include "render/video/video_options.hpp"
#include "render/video/video_reader.hpp"
#include "render/video/video_writer.hpp"
#include "stimuli/stimulus_conditions.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;

constexpr int kConditions = static_cast<int>(kStimulusConditions.size());
constexpr int kAudioRate = 48000;
constexpr int kMinimumTextSize = 9;  // px: below this DejaVu Sans is no longer legible
constexpr Colour8 kWhite{255, 255, 255};
constexpr Colour8 kHighlight{255, 176, 0};  // amber: the quadrant being heard
constexpr Colour8 kBandColour{0, 0, 0};
constexpr double kBandOpacity = 0.6;
constexpr Colour8 kSheetBackground{28, 28, 28};
constexpr Colour8 kSheetText{220, 220, 220};

std::string condition_name(int condition) {
  return std::string(kStimulusConditions[condition].name);
}

// A piece of a label drawn in one style; or, without text, a middle dot (drawn as a square,
// as OpenImageIO cannot draw U+00B7).
struct TextRun {
  std::string text;
  bool bold = false;
  Colour8 colour = kWhite;
};
const TextRun kDot{};

// Horizontal space between runs, and how far ink reaches above and below the baseline at a
// size (from letters with ascenders and descenders, so that every band has the same height).
int run_gap(int size) { return std::max(3, size * 3 / 5); }
PixelBox line_extent(int size) { return text_extent("Ag(y", TextStyle{.size = size}); }

int dot_size(int size) { return std::max(2, size / 6); }

int run_width(const TextRun& run, int size) {
  if (run.text.empty()) return dot_size(size);
  return text_extent(run.text, TextStyle{.size = size, .bold = run.bold}).x1;
}

int runs_width(const std::vector<TextRun>& runs, int size) {
  int width = 0;
  for (std::size_t i = 0; i < runs.size(); ++i)
    width += run_width(runs[i], size) + (i + 1 < runs.size() ? run_gap(size) : 0);
  return width;
}

// The label's text size for a quadrant: about 1/20 of its height, smaller when the words would
// not fit its width; nothing when even the smallest legible size is too wide.
std::optional<int> fitting_size(const std::vector<TextRun>& runs, int width, int height) {
  const int preferred = std::clamp(static_cast<int>(std::lround(height / 20.0)), 10, 32);
  for (int size = preferred; size >= kMinimumTextSize; --size)
    if (runs_width(runs, size) + 2 * std::max(3, size / 2) <= width) return size;
  return std::nullopt;
}

// A translucent dark band across the top or the bottom of `area` holding the runs.
void draw_band(Image8& image, const PixelBox& area, bool at_top, const std::vector<TextRun>& runs,
               int size) {
  const PixelBox line = line_extent(size);
  const int pad = std::max(2, size / 4), margin = std::max(3, size / 2);
  const int band = line.height() + 2 * pad;
  const int top = at_top ? area.y0 : area.y1 - band;
  fill_rectangle(image, PixelBox{area.x0, top, area.x1, top + band}, kBandColour, kBandOpacity);
  int x = area.x0 + margin;
  const int baseline = top + pad - line.y0;
  for (const TextRun& run : runs) {
    if (run.text.empty()) {
      const int d = dot_size(size);
      const int centre = baseline + text_extent("x", TextStyle{.size = size}).y0 / 2;
      fill_rectangle(image, PixelBox{x, centre - d / 2, x + d, centre - d / 2 + d}, run.colour);
    } else {
      draw_text(image, x, baseline, run.text,
                TextStyle{.size = size, .bold = run.bold, .colour = run.colour});
    }
    x += run_width(run, size) + run_gap(size);
  }
}

// The runs of a label, in full when they fit the quadrant, else the condition's name alone.
void draw_fitted_band(Image8& image, const PixelBox& area, bool at_top,
                      const std::vector<TextRun>& full, const std::vector<TextRun>& brief) {
  if (const std::optional<int> size = fitting_size(full, area.width(), area.height())) {
    draw_band(image, area, at_top, full, *size);
  } else {
    draw_band(image, area, at_top, brief,
              fitting_size(brief, area.width(), area.height()).value_or(kMinimumTextSize));
  }
}

void draw_border(Image8& image, const PixelBox& area, int thickness, const Colour8& colour) {
  const PixelBox& a = area;
  const int t = thickness;
  fill_rectangle(image, PixelBox{a.x0, a.y0, a.x1, a.y0 + t}, colour);
  fill_rectangle(image, PixelBox{a.x0, a.y1 - t, a.x1, a.y1}, colour);
  fill_rectangle(image, PixelBox{a.x0, a.y0, a.x0 + t, a.y1}, colour);
  fill_rectangle(image, PixelBox{a.x1 - t, a.y0, a.x1, a.y1}, colour);
}

void copy_into(Image8& target, const Image8& source, int left, int top) {
  for (int y = 0; y < source.height; ++y)
    std::copy_n(
        source.rgb.begin() + 3 * static_cast<std::ptrdiff_t>(y) * source.width, 3 * source.width,
        target.rgb.begin() + 3 * (static_cast<std::ptrdiff_t>(top + y) * target.width + left));
}

// Area-average down-scaling: each output pixel is the mean of the source area it covers, with
// fractional weights for partly covered source pixels; separable (rows, then columns).
std::vector<std::vector<std::pair<int, double>>> area_weights(int from, int to) {
  std::vector<std::vector<std::pair<int, double>>> weights(static_cast<std::size_t>(to));
  const double scale = static_cast<double>(from) / to;
  for (int o = 0; o < to; ++o) {
    const double begin = o * scale, end = (o + 1) * scale;
    for (int i = static_cast<int>(std::floor(begin)); i < std::min(from, int(std::ceil(end)));
         ++i) {
      const double overlap = std::min(end, i + 1.0) - std::max(begin, static_cast<double>(i));
      if (overlap > 0) weights[o].emplace_back(i, overlap / scale);
    }
  }
  return weights;
}

Image8 downscale(const Image8& image, int width, int height) {
  if (width == image.width && height == image.height) return image;
  const auto across = area_weights(image.width, width), down = area_weights(image.height, height);
  std::vector<double> rows(3u * width * image.height, 0.0);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < width; ++x)
      for (const auto& [i, w] : across[x])
        for (int c = 0; c < 3; ++c)
          rows[3u * (y * width + x) + c] += w * image.rgb[3u * (y * image.width + i) + c];
  Image8 out{width, height, std::vector<std::uint8_t>(3u * width * height)};
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (int c = 0; c < 3; ++c) {
        double sum = 0;
        for (const auto& [j, w] : down[y]) sum += w * rows[3u * (j * width + x) + c];
        out.rgb[3u * (y * width + x) + c] =
            static_cast<std::uint8_t>(std::clamp(std::lround(sum), 0L, 255L));
      }
  return out;
}

// What the four stimuli share, read from their headers and checked against C1's.
struct StimulusFormat {
  int width = 0, height = 0, fps_numerator = 0, fps_denominator = 1;
  int frames = 0;
};

// Frames by decoding, for a container that declares none.
int count_frames(const fs::path& file) {
  VideoReader reader(file);
  while (reader.next_frame()) {
  }
  return reader.frames_read();
}

StimulusFormat format_of(const fs::path& file) {
  const VideoReader reader(file);
  StimulusFormat f{reader.width(), reader.height(), reader.fps_numerator(),
                   reader.fps_denominator(), static_cast<int>(reader.declared_frames())};
  if (reader.declared_frames() <= 0 || reader.declared_frames() > 10'000'000)
    f.frames = count_frames(file);
  if (f.frames <= 0) throw Error(file.string(), "holds no video frames");
  return f;
}

StimulusFormat check_stimuli(const std::array<fs::path, 4>& files) {
  for (int c = 0; c < kConditions; ++c) {
    std::error_code ec;
    if (!fs::is_regular_file(files[c], ec))
      throw Error(files[c].string(), "no such file (the " + condition_name(c) + " stimulus)");
  }
  const StimulusFormat first = format_of(files[0]);
  for (int c = 1; c < kConditions; ++c) {
    const StimulusFormat f = format_of(files[c]);
    const std::string against = ", " + files[0].string() + " has ";
    if (f.width != first.width || f.height != first.height)
      throw Error(files[c].string(), fmt::format("picture is {}x{}{}{}x{}", f.width, f.height,
                                                 against, first.width, first.height));
    if (f.fps_numerator != first.fps_numerator || f.fps_denominator != first.fps_denominator)
      throw Error(files[c].string(),
                  fmt::format("frame rate is {}/{}{}{}/{}", f.fps_numerator, f.fps_denominator,
                              against, first.fps_numerator, first.fps_denominator));
    if (f.frames != first.frames)
      throw Error(files[c].string(),
                  fmt::format("has {} frames{}{}", f.frames, against, first.frames));
  }
  if (first.width % 2 != 0 || first.height % 2 != 0)
    throw Error(files[0].string(), fmt::format("picture is {}x{}: the grid needs even sizes",
                                               first.width, first.height));
  return first;
}

// Sample where turn `turn` of `frames` frames starts: floor(turn * frames / fps * 48000), so
// that the whole track lasts exactly turns * frames / fps, to the sample below.
std::size_t turn_start(int turn, const StimulusFormat& f) {
  const long long numerator =
      static_cast<long long>(turn) * f.frames * kAudioRate * f.fps_denominator;
  return static_cast<std::size_t>(numerator / f.fps_numerator);
}

// The grid's sound: each turn's condition, at 48 kHz, cut or padded to its turn.
Audio grid_sound(const std::array<fs::path, 4>& files, const std::vector<int>& turns,
                 const StimulusFormat& f) {
  Audio sound;
  sound.sample_rate = kAudioRate;
  sound.samples.assign(turn_start(static_cast<int>(turns.size()), f), 0.0f);
  for (std::size_t t = 0; t < turns.size(); ++t) {
    const fs::path& file = files[turns[t]];
    std::vector<float> track;
    try {
      track = resample_mono(read_video_audio(file), kAudioRate);
    } catch (const Error& e) {
      const std::string message = e.what();
      throw Error(message.starts_with(file.string()) ? message : file.string() + ": " + message);
    }
    const std::size_t begin = turn_start(static_cast<int>(t), f);
    const std::size_t length = turn_start(static_cast<int>(t) + 1, f) - begin;
    std::copy_n(track.begin(), std::min(length, track.size()),
                sound.samples.begin() + static_cast<std::ptrdiff_t>(begin));
  }
  return sound;
}

// Which frames the contact sheet shows.
std::vector<int> sheet_frame_indices(int columns, int frames) {
  columns = std::min(columns, frames);
  if (columns == 1) return {frames / 2};
  std::vector<int> indices;
  for (int j = 0; j < columns; ++j)
    indices.push_back(
        static_cast<int>(std::lround(static_cast<double>(j) * (frames - 1) / (columns - 1))));
  return indices;
}

struct SheetLayout {
  std::vector<int> frames;
  int thumb_width = 0, thumb_height = 0;
  int width() const {
    return kSheetLabelWidth + kSheetGap +
           static_cast<int>(frames.size()) * (thumb_width + kSheetGap);
  }
  int height() const { return kSheetHeaderHeight + kConditions * (thumb_height + kSheetGap); }
  int column_x(int j) const { return kSheetLabelWidth + kSheetGap + j * (thumb_width + kSheetGap); }
  int row_y(int c) const { return kSheetHeaderHeight + c * (thumb_height + kSheetGap); }
};

SheetLayout sheet_layout(const GridOptions& options, const StimulusFormat& f) {
  SheetLayout layout;
  layout.frames = sheet_frame_indices(options.sheet_frames, f.frames);
  layout.thumb_width = std::min(options.thumbnail_width, f.width);
  layout.thumb_height = std::max(1, static_cast<int>(std::lround(static_cast<double>(f.height) *
                                                                 layout.thumb_width / f.width)));
  return layout;
}

// Draws text in the sheet's light grey, shrunk until it fits `width`.
void draw_fitted(Image8& sheet, int x, int baseline, const std::string& text, int size, bool bold,
                 int width) {
  while (size > kMinimumTextSize &&
         text_extent(text, TextStyle{.size = size, .bold = bold}).x1 > width)
    --size;
  draw_text(sheet, x, baseline, text, TextStyle{.size = size, .bold = bold, .colour = kSheetText});
}

Image8 contact_sheet(const SheetLayout& layout, const std::array<std::vector<Image8>, 4>& thumbs,
                     const StimulusFormat& f, const std::string& utterance) {
  Image8 sheet{layout.width(), layout.height(),
               std::vector<std::uint8_t>(3u * layout.width() * layout.height())};
  fill_rectangle(sheet, PixelBox{0, 0, sheet.width, sheet.height}, kSheetBackground);
  const int label_room = kSheetLabelWidth - 2 * kSheetGap;
  draw_fitted(sheet, kSheetGap, kSheetHeaderHeight - 10, utterance, 16, true, label_room);
  for (std::size_t j = 0; j < layout.frames.size(); ++j) {
    const int x = layout.column_x(static_cast<int>(j));
    const double seconds =
        static_cast<double>(layout.frames[j]) * f.fps_denominator / f.fps_numerator;
    const std::string stamp = fmt::format("{:.2f} s", seconds);
    const TextStyle style{.size = 14, .colour = kSheetText};
    const int centred = x + (layout.thumb_width - text_extent(stamp, style).x1) / 2;
    draw_text(sheet, std::max(x, centred), kSheetHeaderHeight - 10, stamp, style);
  }
  const int big = std::clamp(layout.thumb_height / 4, 10, 22);
  const int small = std::clamp(layout.thumb_height / 6, kMinimumTextSize, 14);
  for (int c = 0; c < kConditions; ++c) {
    const int y = layout.row_y(c);
    const auto [motion, sound] = condition_words(c);
    int baseline = y - line_extent(big).y0;
    draw_fitted(sheet, kSheetGap, baseline, condition_name(c), big, true, label_room);
    baseline += line_extent(big).y1 - line_extent(small).y0 + 2;
    draw_fitted(sheet, kSheetGap, baseline, motion, small, false, label_room);
    baseline += line_extent(small).height() + 1;
    draw_fitted(sheet, kSheetGap, baseline, sound, small, false, label_room);
    for (std::size_t j = 0; j < thumbs[c].size(); ++j)
      copy_into(sheet, thumbs[c][j], layout.column_x(static_cast<int>(j)), y);
  }
  return sheet;
}

std::vector<int> audio_turns(GridAudio audio) {
  switch (audio) {
    case GridAudio::C1: return {0};
    case GridAudio::C2: return {1};
    case GridAudio::C3: return {2};
    case GridAudio::C4: return {3};
    case GridAudio::Turns: return {0, 1, 2, 3};
  }
  return {0};
}

std::string audio_name(GridAudio audio) {
  return audio == GridAudio::Turns ? "turns" : condition_name(audio_turns(audio)[0]);
}

void check_options(const GridOptions& options) {
  if (options.utterance.empty()) throw Error("grid: no utterance name given");
  if (options.out.empty()) throw Error("grid: no output video given");
  if (options.sheet_frames < 1)
    throw Error(
        fmt::format("grid: the sheet needs at least 1 frame, not {}", options.sheet_frames));
  if (options.thumbnail_width < 16)
    throw Error(fmt::format("grid: thumbnails of {} px are too narrow (16 at least)",
                            options.thumbnail_width));
}

}  // namespace

GridAudio parse_grid_audio(const std::string& text) {
  if (text == "turns") return GridAudio::Turns;
  for (int c = 0; c < kConditions; ++c)
    if (text == condition_name(c) || text == fmt::format("c{}", c + 1))
      return static_cast<GridAudio>(c);
  throw Error("grid audio '" + text + "' is none of C1, C2, C3, C4, turns");
}

std::array<fs::path, 4> condition_files(const fs::path& stimuli, const std::string& utterance) {
  std::array<fs::path, 4> files;
  for (int c = 0; c < kConditions; ++c)
    files[c] = stimuli / condition_name(c) / (utterance + ".mp4");
  return files;
}

std::pair<std::string, std::string> condition_words(int condition) {
  const StimulusCondition& c = kStimulusConditions[condition];
  return {c.synthesized_motion ? "synthesized motion" : "original motion",
          c.synthesized_audio ? "synthesized audio" : "original audio"};
}

Image8 grid_picture(const std::array<const Image8*, 4>& frames, int heard) {
  const int w = frames[0]->width, h = frames[0]->height;
  Image8 grid{2 * w, 2 * h, std::vector<std::uint8_t>(12u * w * h)};
  for (int c = 0; c < kConditions; ++c) {
    const PixelBox area{(c % 2) * w, (c / 2) * h, (c % 2 + 1) * w, (c / 2 + 1) * h};
    copy_into(grid, *frames[c], area.x0, area.y0);
    const Colour8 tag_colour = c == heard ? kHighlight : kWhite;
    const auto [motion, sound] = condition_words(c);
    draw_fitted_band(grid, area, true,
                     {{condition_name(c), true, tag_colour}, {motion}, kDot, {sound}},
                     {{condition_name(c), true, tag_colour}});
    if (c != heard) continue;
    draw_fitted_band(grid, area, false,
                     {{"now hearing", false, kHighlight}, {condition_name(c), true, kHighlight}},
                     {{"hearing", false, kHighlight}, {condition_name(c), true, kHighlight}});
    draw_border(grid, area, std::max(3, h / 80), kHighlight);
  }
  return grid;
}

GridResult make_comparison_grid(const WorkLayout& work, const GridOptions& options) {
  check_options(options);
  const std::array<fs::path, 4> files = condition_files(work.stimuli, options.utterance);
  const StimulusFormat format = check_stimuli(files);
  const std::vector<int> turns = audio_turns(options.audio);
  const bool highlight = options.audio == GridAudio::Turns;

  GridResult result;
  result.out = options.out;
  result.sheet =
      options.sheet.empty() ? fs::path(options.out).replace_extension(".png") : options.sheet;
  result.width = 2 * format.width;
  result.height = 2 * format.height;
  result.stimulus_frames = format.frames;
  result.frames = format.frames * static_cast<int>(turns.size());
  result.fps_numerator = format.fps_numerator;
  result.fps_denominator = format.fps_denominator;
  result.audio = options.audio;

  const VideoOptions settings{.width = result.width,
                              .height = result.height,
                              .fps_numerator = format.fps_numerator,
                              .fps_denominator = format.fps_denominator,
                              .crf = options.crf,
                              .preset = options.preset};
  VideoWriter writer(options.out, settings, grid_sound(files, turns, format));
  if (writer.frames_expected() != result.frames)
    throw Error(options.out.string(), fmt::format("the sound covers {} frames, not {}",
                                                  writer.frames_expected(), result.frames));

  const SheetLayout layout = sheet_layout(options, format);
  std::array<std::vector<Image8>, 4> thumbs;
  for (std::size_t t = 0; t < turns.size(); ++t) {
    std::array<std::unique_ptr<VideoReader>, 4> readers;
    for (int c = 0; c < kConditions; ++c) readers[c] = std::make_unique<VideoReader>(files[c]);
    std::size_t next_thumb = 0;
    for (int k = 0; k < format.frames; ++k) {
      std::array<Image8, 4> frames;
      std::array<const Image8*, 4> pointers{};
      for (int c = 0; c < kConditions; ++c) {
        std::optional<Image8> frame = readers[c]->next_frame();
        if (!frame)
          throw Error(files[c].string(), fmt::format("ends after {} frames, its header declares {}",
                                                     k, format.frames));
        frames[c] = std::move(*frame);
        pointers[c] = &frames[c];
      }
      writer.write_frame(grid_picture(pointers, highlight ? turns[t] : -1));
      // The sheet's thumbnails come from the first turn's frames, before labelling.
      while (t == 0 && next_thumb < layout.frames.size() && layout.frames[next_thumb] == k) {
        for (int c = 0; c < kConditions; ++c)
          thumbs[c].push_back(downscale(frames[c], layout.thumb_width, layout.thumb_height));
        ++next_thumb;
      }
    }
  }
  writer.finish();

  const Image8 sheet = contact_sheet(layout, thumbs, format, options.utterance);
  write_png(result.sheet, sheet);
  result.sheet_width = sheet.width;
  result.sheet_height = sheet.height;
  result.sheet_columns = static_cast<int>(layout.frames.size());
  return result;
}

std::string format_grid_summary(const GridResult& r) {
  return fmt::format(
      "grid: {} ({}x{}, {} frames at {}/{} fps, sound {})\n"
      "sheet: {} ({}x{}, {} frames of each condition)\n",
      r.out.string(), r.width, r.height, r.frames, r.fps_numerator, r.fps_denominator,
      audio_name(r.audio), r.sheet.string(), r.sheet_width, r.sheet_height, r.sheet_columns);
}

}  // namespace lasyn
