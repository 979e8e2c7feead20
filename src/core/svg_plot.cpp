#include "core/svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iterator>
#include <tuple>
#include <utility>

#include "core/error.hpp"
#include "core/markup_escape.hpp"

namespace lasyn {
namespace {

// Matplotlib's "tab10": distinct, readable on white and for most colour-blind readers.
constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr double kFontSize = 12, kTitleFontSize = 14;
// Layout needs text widths without a font engine: sans-serif glyphs average 0.6 em.
constexpr double kCharWidth = 0.6 * kFontSize;
constexpr double kTickLength = 5, kGap = 4;
constexpr double kRightMargin = 20;
constexpr double kMinPlotSize = 20;
constexpr double kMarkerRadius = 2.5, kClipMargin = kMarkerRadius + 1;
constexpr int kTargetIntervals = 6;
constexpr int kMaxTicks = 40;
// Points far outside a forced axis range are clipped; clamping keeps their text short.
constexpr double kMaxCoordinate = 1e6;

// Fixed-point or scientific text, independent of the locale.
std::string number(double value, std::chars_format format, int precision) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value + 0.0, format, precision);
  return std::string(buffer, result.ptr);
}

std::string coordinate(double pixels) {
  return number(std::round(std::clamp(pixels, -kMaxCoordinate, kMaxCoordinate) * 100) / 100,
                std::chars_format::fixed, 2);
}

// A drawn axis: its range and the round values where it has ticks.
struct Axis {
  double min = 0, max = 1;
  double step = 1;
  int exponent = 0;  // step = {1, 2, 5} x 10^exponent
  std::vector<double> ticks;

  double fraction(double v) const { return (v - min) / (max - min); }

  std::string label(double v) const {
    double largest = 0;
    for (double t : ticks) largest = std::max(largest, std::abs(t));
    if (exponent < -4 || largest >= 1e6) {
      if (v == 0) return "0";  // and largest > 0, since there is another, non-zero tick
      // Enough significant digits to tell ticks one step apart.
      const int digits = static_cast<int>(std::floor(std::log10(largest))) - exponent;
      return number(v, std::chars_format::scientific, std::clamp(digits, 0, 16));
    }
    return number(v, std::chars_format::fixed, std::max(0, -exponent));
  }
};

// The 1, 2 or 5 times a power of ten that divides `span` into about kTargetIntervals.
std::pair<double, int> nice_step(double span, bool integer) {
  // Spans near the smallest doubles would make the logarithm meaningless.
  const double raw = std::max(span / kTargetIntervals, 1e-300);
  int exponent = static_cast<int>(std::floor(std::log10(raw)));
  const double scale = std::pow(10.0, exponent);
  const double fraction = raw / scale;
  double mantissa = fraction <= 1 ? 1 : fraction <= 2 ? 2 : fraction <= 5 ? 5 : 10;
  if (mantissa == 10) {
    mantissa = 1;
    ++exponent;
  }
  if (integer && exponent < 0) return {1.0, 0};
  return {mantissa * std::pow(10.0, exponent), exponent};
}

struct Range {
  bool empty = true;
  double min = 0, max = 0;
  void add(double v) {
    min = empty ? v : std::min(min, v);
    max = empty ? v : std::max(max, v);
    empty = false;
  }
};

// Data range, or the forced limits; widened so that it is never empty or a single value.
std::pair<double, double> raw_limits(const Range& data, std::optional<double> forced_min,
                                     std::optional<double> forced_max) {
  double lo = forced_min.value_or(data.empty ? 0 : data.min);
  double hi = forced_max.value_or(data.empty ? 1 : data.max);
  if (!(hi > lo)) {  // constant data, or data on the wrong side of one forced limit
    const double anchor = forced_min ? lo : hi;
    const double pad = std::max(std::abs(anchor) * 0.1, anchor == 0 ? 1.0 : 1e-300);
    if (forced_min) {
      hi = lo + pad;
    } else if (forced_max) {
      lo = hi - pad;
    } else {
      lo -= pad;
      hi += pad;
    }
  }
  return {lo, hi};
}

Axis make_axis(const Range& data, std::optional<double> forced_min,
               std::optional<double> forced_max, bool integer, const std::string& name) {
  auto [lo, hi] = raw_limits(data, forced_min, forced_max);
  if (!std::isfinite(hi - lo) || !(hi > lo)) {
    throw Error(name + " range is too wide or too narrow to draw");
  }
  Axis axis;
  std::tie(axis.step, axis.exponent) = nice_step(hi - lo, integer);
  // Free ends move out to the next tick, so the data ends on a round value.
  axis.min = forced_min ? lo : std::floor(lo / axis.step) * axis.step;
  axis.max = forced_max ? hi : std::ceil(hi / axis.step) * axis.step;
  if (!(axis.max > axis.min) || !std::isfinite(axis.min) || !std::isfinite(axis.max)) {
    axis.min = lo;
    axis.max = hi;
  }
  const double first = std::ceil(axis.min / axis.step - 1e-9);
  for (int i = 0; i < kMaxTicks; ++i) {
    const double tick = (first + i) * axis.step;
    if (!(tick <= axis.max + axis.step * 1e-9)) break;
    if (axis.ticks.empty() || tick > axis.ticks.back()) axis.ticks.push_back(tick);
  }
  return axis;
}

// How errors name the plot: by its title when it has one.
std::string plot_name(const Plot& plot) {
  return plot.title.empty() ? "plot" : "plot \"" + plot.title + "\"";
}

void check_series(const PlotSeries& s, std::size_t index, const std::string& plot) {
  const std::string name =
      fmt::format("{}: series {}{}", plot, index, s.label.empty() ? "" : " (\"" + s.label + "\")");
  if (s.x.size() != s.y.size()) {
    throw Error(fmt::format("{}: {} x values but {} y values", name, s.x.size(), s.y.size()));
  }
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
      throw Error(fmt::format("{}: point {} is not finite", name, i));
    }
  }
}

void check_limits(std::optional<double> lo, std::optional<double> hi, const std::string& axis) {
  for (const auto& limit : {lo, hi}) {
    if (limit && !std::isfinite(*limit)) throw Error(axis + " limit is not finite");
  }
  if (lo && hi && !(*hi > *lo)) throw Error(axis + " maximum must exceed the minimum");
}

// Where things go, in pixels.
struct Frame {
  double left, top, width, height;
  Axis x, y;
  double px(double v) const { return left + x.fraction(v) * width; }
  double py(double v) const { return top + height - y.fraction(v) * height; }
};

Frame layout(const Plot& plot) {
  Range xs, ys;
  for (const PlotSeries& s : plot.series) {
    for (double v : s.x) xs.add(v);
    for (double v : s.y) ys.add(v);
  }
  Frame f;
  const std::string name = plot_name(plot);
  f.x = make_axis(xs, plot.x_min, plot.x_max, plot.integer_x_ticks, name + ": the x");
  f.y = make_axis(ys, plot.y_min, plot.y_max, false, name + ": the y");
  std::size_t widest = 0;
  for (double t : f.y.ticks) widest = std::max(widest, f.y.label(t).size());
  // Room for the rotated y label, the tick labels and the tick marks.
  f.left = 4 * kGap + kFontSize + kCharWidth * static_cast<double>(widest) + kGap + kTickLength;
  f.top = plot.title.empty() ? 2 * kFontSize : 2 * kTitleFontSize + kGap;
  const double bottom = kTickLength + 2 * kGap + 2 * kFontSize + kFontSize;
  f.width = plot.width - f.left - kRightMargin;
  f.height = plot.height - f.top - bottom;
  if (!(f.width >= kMinPlotSize && f.height >= kMinPlotSize)) {
    throw Error(fmt::format("{}: {} x {} pixels leave no room for the plot area", name, plot.width,
                            plot.height));
  }
  return f;
}

std::string text(double x, double y, const std::string& content, const std::string& attributes) {
  return "<text x=\"" + coordinate(x) + "\" y=\"" + coordinate(y) + "\"" +
         (attributes.empty() ? "" : " " + attributes) + ">" + markup_escape(content) + "</text>\n";
}

std::string rect(double x, double y, double width, double height, const std::string& attributes) {
  return "<rect x=\"" + coordinate(x) + "\" y=\"" + coordinate(y) + "\" width=\"" +
         coordinate(width) + "\" height=\"" + coordinate(height) + "\"" +
         (attributes.empty() ? "" : " " + attributes) + "/>";
}

std::string line(double x1, double y1, double x2, double y2) {
  return "<line x1=\"" + coordinate(x1) + "\" y1=\"" + coordinate(y1) + "\" x2=\"" +
         coordinate(x2) + "\" y2=\"" + coordinate(y2) + "\"/>\n";
}

std::string grid_and_ticks(const Frame& f) {
  const double right = f.left + f.width, bottom = f.top + f.height;
  std::string grid = "<g class=\"grid\" stroke=\"#e0e0e0\" stroke-width=\"1\">\n";
  std::string marks = "<g class=\"ticks\" stroke=\"black\" stroke-width=\"1\">\n";
  std::string labels = "<g class=\"x-tick-labels\" text-anchor=\"middle\">\n";
  for (double t : f.x.ticks) {
    grid += line(f.px(t), f.top, f.px(t), bottom);
    marks += line(f.px(t), bottom, f.px(t), bottom + kTickLength);
    labels += text(f.px(t), bottom + kTickLength + kGap + kFontSize, f.x.label(t), "");
  }
  labels += "</g>\n<g class=\"y-tick-labels\" text-anchor=\"end\">\n";
  for (double t : f.y.ticks) {
    grid += line(f.left, f.py(t), right, f.py(t));
    marks += line(f.left - kTickLength, f.py(t), f.left, f.py(t));
    labels += text(f.left - kTickLength - kGap, f.py(t) + kFontSize / 3, f.y.label(t), "");
  }
  return grid + "</g>\n" + marks + "</g>\n" + labels + "</g>\n";
}

std::string series_shapes(const Frame& f, const PlotSeries& s, const std::string& colour) {
  std::string out;
  const std::string c = markup_escape(colour);
  if (s.style != PlotSeries::Style::Points && !s.x.empty()) {
    out += "<polyline class=\"series\" fill=\"none\" stroke=\"" + c +
           "\" stroke-width=\"1.5\" points=\"";
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (i > 0) out += ' ';
      out += coordinate(f.px(s.x[i])) + "," + coordinate(f.py(s.y[i]));
    }
    out += "\"/>\n";
  }
  if (s.style != PlotSeries::Style::Line) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      out += "<circle cx=\"" + coordinate(f.px(s.x[i])) + "\" cy=\"" + coordinate(f.py(s.y[i])) +
             "\" r=\"" + coordinate(kMarkerRadius) + "\" fill=\"" + c + "\"/>\n";
    }
  }
  return out;
}

// Explicit colours, then the palette in order for the series without one.
std::vector<std::string> series_colours(const Plot& plot) {
  std::vector<std::string> colours;
  std::size_t next = 0;
  for (const PlotSeries& s : plot.series) {
    colours.push_back(s.colour.empty() ? kPalette[next++ % std::size(kPalette)] : s.colour);
  }
  return colours;
}

std::string legend(const Frame& f, const Plot& plot, const std::vector<std::string>& colours) {
  std::size_t entries = 0, widest = 0;
  for (const PlotSeries& s : plot.series) {
    if (s.label.empty()) continue;
    ++entries;
    widest = std::max(widest, s.label.size());
  }
  if (entries == 0) return "";
  const double row = kFontSize + 6, sample = 20;
  const double width = 3 * kGap + sample + kCharWidth * static_cast<double>(widest) + kGap;
  const double height = row * static_cast<double>(entries) + kGap;
  const double x = f.left + f.width - width - kGap,
               y = plot.legend_below ? f.top + f.height - height - kGap : f.top + kGap;
  std::string out =
      "<g class=\"legend\">\n" +
      rect(x, y, width, height, "fill=\"white\" fill-opacity=\"0.85\" stroke=\"#999999\"") + "\n";
  double cy = y + kGap / 2 + row / 2;
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    const PlotSeries& s = plot.series[i];
    if (s.label.empty()) continue;
    const std::string c = markup_escape(colours[i]);
    if (s.style != PlotSeries::Style::Points) {
      out += "<line x1=\"" + coordinate(x + kGap) + "\" y1=\"" + coordinate(cy) + "\" x2=\"" +
             coordinate(x + kGap + sample) + "\" y2=\"" + coordinate(cy) + "\" stroke=\"" + c +
             "\" stroke-width=\"1.5\"/>\n";
    }
    if (s.style != PlotSeries::Style::Line) {
      out += "<circle cx=\"" + coordinate(x + kGap + sample / 2) + "\" cy=\"" + coordinate(cy) +
             "\" r=\"" + coordinate(kMarkerRadius) + "\" fill=\"" + c + "\"/>\n";
    }
    out += text(x + 2 * kGap + sample, cy + kFontSize / 3, s.label, "");
    cy += row;
  }
  return out + "</g>\n";
}

std::string titles(const Frame& f, const Plot& plot) {
  std::string out;
  if (!plot.title.empty()) {
    out += text(plot.width / 2.0, kTitleFontSize + kGap, plot.title,
                "class=\"title\" text-anchor=\"middle\" font-size=\"" +
                    number(kTitleFontSize, std::chars_format::fixed, 0) + "\"");
  }
  if (!plot.x_label.empty()) {
    out += text(f.left + f.width / 2, plot.height - kGap - kFontSize / 3, plot.x_label,
                "class=\"x-label\" text-anchor=\"middle\"");
  }
  if (!plot.y_label.empty()) {
    // Rotated about its own origin, which simple renderers handle as well as browsers.
    out += text(0, 0, plot.y_label,
                "class=\"y-label\" text-anchor=\"middle\" transform=\"translate(" +
                    coordinate(kGap + kFontSize) + " " + coordinate(f.top + f.height / 2) +
                    ") rotate(-90)\"");
  }
  return out;
}

}  // namespace

std::string format_svg_plot(const Plot& plot) {
  const std::string name = plot_name(plot);
  for (std::size_t i = 0; i < plot.series.size(); ++i) check_series(plot.series[i], i, name);
  check_limits(plot.x_min, plot.x_max, name + ": the x");
  check_limits(plot.y_min, plot.y_max, name + ": the y");
  const Frame f = layout(plot);
  const std::string size = fmt::format("{}\" height=\"{}", plot.width, plot.height);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += fmt::format("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" viewBox=\"0 0 {} {}",
                     size, plot.width, plot.height) +
         "\" font-family=\"sans-serif\" font-size=\"" +
         number(kFontSize, std::chars_format::fixed, 0) + "\">\n";
  // Clipping hides what lies beyond forced axis limits; the margin keeps whole the markers of
  // points on the box's edges, where round automatic limits put the extreme data.
  const double m = kClipMargin;
  out += "<defs><clipPath id=\"plot-clip\">" +
         rect(f.left - m, f.top - m, f.width + 2 * m, f.height + 2 * m, "") +
         "</clipPath></defs>\n";
  out += "<rect width=\"" + size + "\" fill=\"white\"/>\n";
  out += grid_and_ticks(f);
  const std::vector<std::string> colours = series_colours(plot);
  out += "<g clip-path=\"url(#plot-clip)\">\n";
  for (std::size_t i = 0; i < plot.series.size(); ++i) {
    out += series_shapes(f, plot.series[i], colours[i]);
  }
  out += "</g>\n";
  out +=
      rect(f.left, f.top, f.width, f.height, "class=\"plot-area\" fill=\"none\" stroke=\"black\"") +
      "\n";
  out += legend(f, plot, colours);
  out += titles(f, plot);
  return out + "</svg>\n";
}

}  // namespace lasyn
