#include "report/run_report_stimuli.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <optional>

#include "core/error.hpp"
#include "formats/stimulus_manifest.hpp"
#include "render/film/png_file.hpp"
#include "render/video/video_reader.hpp"
#include "report/run_report_html.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;

std::int64_t frame_count(const fs::path& path) {
  VideoReader reader(path);
  if (reader.declared_frames() > 0) return reader.declared_frames();
  while (reader.next_frame()) {
  }
  return reader.frames_read();
}

// The frame in the middle of a video: what its laugh looks like at its height.
Image8 middle_frame(const fs::path& path) {
  const std::int64_t target = frame_count(path) / 2;
  VideoReader reader(path);
  std::optional<Image8> kept;
  for (std::int64_t k = 0; k <= target; ++k) {
    std::optional<Image8> frame = reader.next_frame();
    if (!frame) break;
    kept = std::move(frame);
  }
  if (!kept) throw Error(path.string(), "no picture to make a thumbnail of");
  return *kept;
}

std::string link(const std::string& href, const std::string& text) {
  return "<a href=\"" + markup_escape(href) + "\">" + text + "</a>";
}

// A link from report.html (in the run's directory) to `file`.
std::string href(const WorkLayout& layout, const fs::path& file) {
  return file.lexically_relative(layout.run).generic_string();
}

std::string condition_cell(const WorkLayout& layout, const StimulusRecord& v,
                           const std::string& alt) {
  const fs::path video = layout.stimuli / v.file;
  const Image8 small = thumbnail(middle_frame(video), kThumbnailWidth);
  const std::string image =
      png_image_tag(encode_png(small, video.string()), small.width, small.height, alt);
  return link(href(layout, video), image) + "<br><span class=\"small\">" +
         format_bytes(static_cast<double>(v.bytes)) + " &middot; <code>" +
         markup_escape(v.sha256.substr(0, 12)) + "</code></span>";
}

std::string grid_cell(const WorkLayout& layout, const std::string& laugh) {
  std::vector<std::string> links;
  for (const char* ext : {".mp4", ".png"}) {
    const fs::path file = layout.grids / (laugh + ext);
    if (fs::is_regular_file(file))
      links.push_back(
          link(href(layout, file), ext == std::string(".mp4") ? "grid video" : "contact sheet"));
  }
  if (links.empty()) return "<span class=\"small\">none</span>";
  std::string cell = links.front();
  for (std::size_t i = 1; i < links.size(); ++i) cell += "<br>" + links[i];
  return cell;
}

std::string left_out_table(const StimulusManifest& m) {
  if (m.left_out.empty()) return "<p>No laugh was left out.</p>\n";
  HtmlTable table{{"Left out", "Reason"}, {}, ""};
  for (const LeftOutUtterance& u : m.left_out)
    table.rows.push_back({markup_escape(u.name), markup_escape(u.reason)});
  return format_html_table(table);
}

const char* provenance(bool synthesized) { return synthesized ? "synthesized" : "original"; }

}  // namespace

Image8 thumbnail(const Image8& image, int width) {
  if (image.width <= width) return image;
  const int height = std::max(1, (image.height * width + image.width / 2) / image.width);
  Image8 small{width, height, std::vector<std::uint8_t>(3u * width * height)};
  for (int y = 0; y < height; ++y) {
    const int y0 = y * image.height / height,
              y1 = std::max(y0 + 1, (y + 1) * image.height / height);
    for (int x = 0; x < width; ++x) {
      const int x0 = x * image.width / width, x1 = std::max(x0 + 1, (x + 1) * image.width / width);
      for (int c = 0; c < 3; ++c) {
        unsigned sum = 0;
        for (int sy = y0; sy < y1; ++sy)
          for (int sx = x0; sx < x1; ++sx) sum += image.rgb[3u * (sy * image.width + sx) + c];
        const unsigned count = static_cast<unsigned>((y1 - y0) * (x1 - x0));
        small.rgb[3u * (y * width + x) + c] = static_cast<std::uint8_t>((sum + count / 2) / count);
      }
    }
  }
  return small;
}

StimuliSection stimuli_section(const WorkLayout& layout) {
  const StimulusManifest m = read_stimulus_manifest(layout.stimuli_manifest());
  std::map<std::string, std::map<std::string, const StimulusRecord*>> laughs;
  double total_bytes = 0;
  for (const StimulusRecord& v : m.videos) {
    total_bytes += static_cast<double>(v.bytes);
    laughs[v.utterance][v.condition] = &v;
  }

  StimuliSection section;
  HtmlTable table{{"Laugh"}, {}, "stimuli"};
  for (const ManifestCondition& c : m.conditions) table.header.push_back(markup_escape(c.name));
  table.header.push_back("Grid");
  std::size_t thumbnail_bytes = 0;
  for (const auto& [laugh, videos] : laughs) {
    section.laughs.push_back(laugh);
    const StimulusRecord& first = *videos.begin()->second;
    std::vector<std::string> row = {
        fmt::format("<b>{}</b><br><span class=\"small\">{} s, {} frames</span>",
                    markup_escape(laugh), format_number(first.seconds, 1), first.frames)};
    for (const ManifestCondition& c : m.conditions) {
      const auto found = videos.find(c.name);
      if (found == videos.end()) {
        row.push_back("&ndash;");
        continue;
      }
      row.push_back(condition_cell(layout, *found->second, c.name + " " + laugh));
      thumbnail_bytes += row.back().size();
      ++section.thumbnails;
    }
    row.push_back(grid_cell(layout, laugh));
    table.rows.push_back(std::move(row));
  }

  std::string legend;
  for (std::size_t i = 0; i < m.conditions.size(); ++i) {
    const ManifestCondition& c = m.conditions[i];
    legend += (i ? ", " : "") + markup_escape(c.name) + " = " + provenance(c.synthesized_motion) +
              " motion with " + provenance(c.synthesized_audio) + " audio";
  }
  section.html = fmt::format(
      "<p>{} of {} laughs eligible; {} videos, {} in all. {}.</p>\n"
      "<p class=\"small\">Thumbnails: the middle frame of each video, at most {} px wide; they "
      "take {} per laugh in this page. Click one to play its video.</p>\n",
      laughs.size(), m.utterances, m.videos.size(), format_bytes(total_bytes), legend,
      kThumbnailWidth,
      format_bytes(laughs.empty() ? 0.0 : double(thumbnail_bytes) / double(laughs.size())));
  section.html += format_html_table(table) + left_out_table(m);
  return section;
}

}  // namespace lasyn
