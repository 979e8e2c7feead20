#pragma once

// The pieces the run report (report.html) is assembled from. The report must open offline and
// from any directory, and be the same bytes for the same run, so everything here is plain
// text transformation: escaping, tables, figures made inline, data: URIs. Nothing refers
// outside the page except relative links to the run's own videos.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/markup_escape.hpp"

namespace lasyn {

// `bytes` as base64 (RFC 4648, with padding).
std::string base64(std::string_view bytes);

// An <img> showing PNG bytes through a data: URI; `alt` is escaped.
std::string png_image_tag(std::string_view png, int width, int height, std::string_view alt);

// An SVG file made fit to sit inside the page: the XML declaration and the xmlns attributes
// (implied in HTML) are dropped, every id is prefixed with `prefix` (and the references to it
// rewritten) so that figures sharing an id ("plot-clip") stay apart, and class="figure" is added
// to the root, which the page's load check counts.
std::string inline_svg(std::string_view svg, const std::string& prefix);

// A number for a table: `decimals` places, or an en dash when it is not finite (nan in CSV,
// null in JSON).
std::string format_number(double value, int decimals);
// A fraction as a percentage with one decimal.
std::string format_percent(double fraction);
// A byte count in kB or MB.
std::string format_bytes(double bytes);

// A table: the header cells, then rows of cells already in HTML (escape text first). Numeric
// columns (all but the first) are right-aligned by the style sheet.
struct HtmlTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string css_class;  // empty: "data"
};
std::string format_html_table(const HtmlTable& table);

// "<section id=ID><h2>TITLE</h2>BODY</section>".
std::string html_section(const std::string& id, const std::string& title, const std::string& body);
// A paragraph saying that an optional input is absent.
std::string missing_note(const std::string& what);

// The whole page: its style sheet, a load check that records in <html>'s attributes how many
// figures were laid out (data-figures-shown of data-figures), how many images decoded
// (data-images-decoded of data-images) and any script error (data-errors), for a headless
// browser to read; the title as <h1>; links to the sections (id, label); then `body`.
std::string html_page(const std::string& title,
                      const std::vector<std::pair<std::string, std::string>>& sections,
                      const std::string& body);

}  // namespace lasyn
