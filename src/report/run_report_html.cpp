#include "report/run_report_html.hpp"

#include <fmt/format.h>

#include <cmath>
#include <set>

namespace lasyn {
namespace {

std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1250px; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 1px solid #bbb; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.6em 0; }
th, td { padding: 2px 8px; border-bottom: 1px solid #e4e4e4; text-align: right; vertical-align: top; }
th:first-child, td:first-child { text-align: left; }
table.facts td:last-child { text-align: left; }
table.stimuli td { text-align: center; } table.stimuli td:first-child { text-align: left; }
.figures { display: flex; flex-wrap: wrap; gap: 12px; align-items: flex-start; }
figure { margin: 0.4em 0; } figcaption { font-size: 0.85em; color: #555; max-width: 560px; }
svg.figure { display: block; max-width: 100%; height: auto; }
img { image-rendering: pixelated; border: 1px solid #ccc; }
.small { font-size: 0.8em; color: #555; } .missing { color: #8a4b00; font-style: italic; }
nav a { margin-right: 1em; }
)";

constexpr const char* kLoadCheck = R"(
var lasynErrors = [];
window.addEventListener('error', function (e) { lasynErrors.push(String(e.message)); });
window.addEventListener('load', function () {
  var figures = 0, images = 0;
  document.querySelectorAll('svg.figure').forEach(function (s) {
    var box = s.getBoundingClientRect();
    if (box.width > 0 && box.height > 0) figures++;
  });
  document.querySelectorAll('img').forEach(function (i) {
    if (i.complete && i.naturalWidth > 0) images++;
  });
  var root = document.documentElement;
  root.setAttribute('data-figures-shown', String(figures));
  root.setAttribute('data-images-decoded', String(images));
  root.setAttribute('data-errors', lasynErrors.join(' | '));
  root.setAttribute('data-checked', 'yes');
});
)";

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
}

// Removes every ` NAME="..."` attribute whose name starts with `name`.
void drop_attributes(std::string& text, const std::string& name) {
  const std::string start = " " + name;
  for (std::size_t at = text.find(start); at != std::string::npos; at = text.find(start, at)) {
    const std::size_t open = text.find('"', at);
    const std::size_t close = open == std::string::npos ? open : text.find('"', open + 1);
    if (close == std::string::npos) break;
    text.erase(at, close + 1 - at);
  }
}

std::set<std::string> ids(const std::string& svg) {
  std::set<std::string> found;
  const std::string start = " id=\"";
  for (std::size_t at = svg.find(start); at != std::string::npos; at = svg.find(start, at + 1)) {
    const std::size_t end = svg.find('"', at + start.size());
    if (end == std::string::npos) break;
    found.insert(svg.substr(at + start.size(), end - at - start.size()));
  }
  return found;
}

}  // namespace

std::string base64(std::string_view bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t word = 0;
    for (std::size_t k = 0; k < 3; ++k)
      word = word << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(word >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

std::string png_image_tag(std::string_view png, int width, int height, std::string_view alt) {
  return fmt::format("<img width=\"{}\" height=\"{}\" alt=\"{}\" src=\"data:image/png;base64,{}\">",
                     width, height, markup_escape(alt), base64(png));
}

std::string inline_svg(std::string_view svg, const std::string& prefix) {
  const std::size_t root = svg.find("<svg");
  std::string out(root == std::string_view::npos ? svg : svg.substr(root));
  drop_attributes(out, "xmlns");
  for (const std::string& id : ids(out)) {
    replace_all(out, " id=\"" + id + "\"", " id=\"" + prefix + id + "\"");
    replace_all(out, "url(#" + id + ")", "url(#" + prefix + id + ")");
    replace_all(out, "href=\"#" + id + "\"", "href=\"#" + prefix + id + "\"");
  }
  if (out.starts_with("<svg")) out.insert(4, " class=\"figure\"");
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string format_number(double value, int decimals) {
  if (!std::isfinite(value)) return "&ndash;";
  return fmt::format("{:.{}f}", value, decimals);
}

std::string format_percent(double fraction) {
  if (!std::isfinite(fraction)) return "&ndash;";
  return fmt::format("{:.1f}%", 100 * fraction);
}

std::string format_bytes(double bytes) {
  if (bytes >= 1e6) return fmt::format("{:.1f} MB", bytes / 1e6);
  return fmt::format("{:.1f} kB", bytes / 1e3);
}

std::string format_html_table(const HtmlTable& table) {
  std::string out =
      "<table class=\"" + (table.css_class.empty() ? "data" : table.css_class) + "\">\n<thead><tr>";
  for (const std::string& cell : table.header) out += "<th>" + cell + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (const auto& row : table.rows) {
    out += "<tr>";
    for (const std::string& cell : row) out += "<td>" + cell + "</td>";
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

std::string html_section(const std::string& id, const std::string& title, const std::string& body) {
  return "<section id=\"" + id + "\">\n<h2>" + markup_escape(title) + "</h2>\n" + body +
         "</section>\n";
}

std::string missing_note(const std::string& what) {
  return "<p class=\"missing\">" + markup_escape(what) + "</p>\n";
}

std::string html_page(const std::string& title,
                      const std::vector<std::pair<std::string, std::string>>& sections,
                      const std::string& body) {
  const std::size_t figures = occurrences(body, "<svg class=\"figure\""),
                    images = occurrences(body, "<img ");
  std::string nav;
  for (const auto& [id, label] : sections)
    nav += fmt::format("<a href=\"#{}\">{}</a>", id, markup_escape(label));
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\" data-figures=\"{}\" data-images=\"{}\">\n<head>\n"
      "<meta charset=\"utf-8\">\n<title>{}</title>\n<style>{}</style>\n"
      "<script>{}</script>\n</head>\n<body>\n<h1>{}</h1>\n<nav>{}</nav>\n{}</body>\n</html>\n",
      figures, images, markup_escape(title), kStyle, kLoadCheck, markup_escape(title), nav, body);
}

}  // namespace lasyn
