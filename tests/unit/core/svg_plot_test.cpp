#include "core/svg_plot.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "core/files.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing_support::CommandResult;
using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::run_command;
using testing_support::ScratchDir;
using testing_support::shell_quoted;

// Runs a Python snippet on the SVG parsed by xml.dom.minidom (bound to `doc`); the exit code
// is non-zero when the SVG is not well-formed XML.
CommandResult python_on_svg(const std::string& svg, const std::string& snippet) {
  const ScratchDir dir("svg_plot");
  write_file(dir / "plot.svg", svg);
  return run_command(
      "/usr/bin/python3 -c 'import sys, xml.dom.minidom\n"
      "doc = xml.dom.minidom.parse(sys.argv[1])\n" +
      snippet + "' " + shell_quoted((dir / "plot.svg").string()) + " 2>&1");
}

// The value of `name` in the first element of `svg` whose opening tag contains `marker`.
std::string attribute(const std::string& svg, const std::string& marker, const std::string& name) {
  const std::size_t at = svg.find(marker);
  if (at == std::string::npos) return "";
  const std::size_t begin = svg.rfind('<', at);
  const std::string tag = svg.substr(begin, svg.find('>', at) - begin);
  const std::size_t key = tag.find(" " + name + "=\"");
  if (key == std::string::npos) return "";
  const std::size_t value = key + name.size() + 3;
  return tag.substr(value, tag.find('"', value) - value);
}

double number_attribute(const std::string& svg, const std::string& marker,
                        const std::string& name) {
  return std::stod(attribute(svg, marker, name));
}

struct Box {
  double left, top, width, height;
};
Box plot_area(const std::string& svg) {
  return {number_attribute(svg, "class=\"plot-area\"", "x"),
          number_attribute(svg, "class=\"plot-area\"", "y"),
          number_attribute(svg, "class=\"plot-area\"", "width"),
          number_attribute(svg, "class=\"plot-area\"", "height")};
}

std::vector<std::pair<double, double>> polyline_points(const std::string& svg,
                                                       std::size_t index = 0) {
  std::size_t at = 0;
  for (std::size_t i = 0; i <= index; ++i) at = svg.find("<polyline", at + 1);
  std::istringstream in(attribute(svg.substr(at), "<polyline", "points"));
  std::vector<std::pair<double, double>> points;
  for (std::string pair; in >> pair;) {
    const std::size_t comma = pair.find(',');
    points.emplace_back(std::stod(pair.substr(0, comma)), std::stod(pair.substr(comma + 1)));
  }
  return points;
}

// The tick labels of one axis ("x" or "y") and their positions along it.
std::vector<std::pair<std::string, double>> tick_labels(const std::string& svg,
                                                        const std::string& axis) {
  const std::size_t begin = svg.find("<g class=\"" + axis + "-tick-labels\"");
  const std::size_t end = svg.find("</g>", begin);
  std::vector<std::pair<std::string, double>> labels;
  for (std::size_t at = svg.find("<text", begin); at < end; at = svg.find("<text", at + 1)) {
    const std::size_t open = svg.find('>', at) + 1;
    const std::string element = svg.substr(at, open - at);
    labels.emplace_back(svg.substr(open, svg.find('<', open) - open),
                        number_attribute(element, "<text", axis));
  }
  return labels;
}

std::vector<std::string> label_texts(const std::string& svg, const std::string& axis) {
  std::vector<std::string> texts;
  for (const auto& [text, position] : tick_labels(svg, axis)) texts.push_back(text);
  return texts;
}

PlotSeries series(std::vector<double> x, std::vector<double> y,
                  PlotSeries::Style style = PlotSeries::Style::Line) {
  PlotSeries s;
  s.x = std::move(x);
  s.y = std::move(y);
  s.style = style;
  return s;
}

// Coordinates are written with two decimals.
constexpr double kPixel = 0.006;

TEST(SvgPlot, MapsDataToThePlotBox) {
  Plot plot;
  plot.x_min = 0;
  plot.x_max = 10;
  plot.y_min = -1;
  plot.y_max = 1;
  plot.series = {series({0, 2.5, 10}, {-1, 0.5, 1})};
  const std::string svg = format_svg_plot(plot);
  const Box box = plot_area(svg);
  EXPECT_GT(box.width, 400);
  EXPECT_GT(box.height, 250);
  const auto points = polyline_points(svg);
  ASSERT_EQ(points.size(), 3u);
  EXPECT_NEAR(points[0].first, box.left, kPixel);
  EXPECT_NEAR(points[0].second, box.top + box.height, kPixel);
  EXPECT_NEAR(points[1].first, box.left + box.width / 4, kPixel);
  EXPECT_NEAR(points[1].second, box.top + box.height / 4, kPixel);  // 0.5 is 3/4 up
  EXPECT_NEAR(points[2].first, box.left + box.width, kPixel);
  EXPECT_NEAR(points[2].second, box.top, kPixel);

  // 10 / 6 rounds up to steps of 2; 2 / 6 to steps of 0.5.
  const auto x_ticks = tick_labels(svg, "x");
  EXPECT_THAT(label_texts(svg, "x"), ElementsAre("0", "2", "4", "6", "8", "10"));
  for (std::size_t i = 0; i < x_ticks.size(); ++i) {
    EXPECT_NEAR(x_ticks[i].second, box.left + box.width * 0.2 * static_cast<double>(i), kPixel);
  }
  EXPECT_THAT(label_texts(svg, "y"), ElementsAre("-1.0", "-0.5", "0.0", "0.5", "1.0"));
}

TEST(SvgPlot, WidensDefaultRangesToRoundTicks) {
  Plot plot;
  plot.series = {series({0.3, 5, 9.7}, {2, 47, 20})};
  const std::string svg = format_svg_plot(plot);
  EXPECT_THAT(label_texts(svg, "x"), ElementsAre("0", "2", "4", "6", "8", "10"));
  EXPECT_THAT(label_texts(svg, "y"), ElementsAre("0", "10", "20", "30", "40", "50"));
  const Box box = plot_area(svg);
  const auto points = polyline_points(svg);
  ASSERT_EQ(points.size(), 3u);
  EXPECT_NEAR(points[0].first, box.left + 0.03 * box.width, kPixel);
  EXPECT_NEAR(points[0].second, box.top + box.height * (1 - 2.0 / 50), kPixel);
  EXPECT_NEAR(points[1].second, box.top + box.height * (1 - 47.0 / 50), kPixel);
}

TEST(SvgPlot, IntegerTicksForCounts) {
  Plot plot;
  plot.series = {series({1, 2, 3}, {1, 4, 9})};
  EXPECT_THAT(label_texts(format_svg_plot(plot), "x"),
              ElementsAre("1.0", "1.5", "2.0", "2.5", "3.0"));
  plot.integer_x_ticks = true;
  EXPECT_THAT(label_texts(format_svg_plot(plot), "x"), ElementsAre("1", "2", "3"));
  // Long ranges keep round integer steps.
  plot.series = {series({1, 99}, {0, 1})};
  EXPECT_THAT(label_texts(format_svg_plot(plot), "x"),
              ElementsAre("0", "20", "40", "60", "80", "100"));
}

TEST(SvgPlot, LabelsLargeAndTinyValuesInScientificNotation) {
  Plot plot;
  plot.series = {series({0, 1}, {0, 3e7})};
  EXPECT_THAT(label_texts(format_svg_plot(plot), "y"),
              ElementsAre("0", "5.0e+06", "1.0e+07", "1.5e+07", "2.0e+07", "2.5e+07", "3.0e+07"));
  plot.series = {series({0, 1}, {-1e-4, 2e-4})};
  EXPECT_THAT(label_texts(format_svg_plot(plot), "y"),
              ElementsAre("-1.0e-04", "-5.0e-05", "0", "5.0e-05", "1.0e-04", "1.5e-04", "2.0e-04"));
}

TEST(SvgPlot, DegenerateDataStillMakesWellFormedCharts) {
  if (oracle_missing(missing_programs({"/usr/bin/python3"}))) return;
  Plot empty;
  empty.title = "nothing";
  const std::string svg = format_svg_plot(empty);
  EXPECT_EQ(python_on_svg(svg, "").exit_code, 0);
  EXPECT_THAT(label_texts(svg, "x"), ElementsAre("0.0", "0.2", "0.4", "0.6", "0.8", "1.0"));
  EXPECT_EQ(svg.find("<polyline"), std::string::npos);

  Plot constant;
  constant.series = {series({1, 2, 3}, {5, 5, 5})};
  const std::string flat = format_svg_plot(constant);
  EXPECT_EQ(python_on_svg(flat, "").exit_code, 0);
  const Box box = plot_area(flat);
  for (const auto& [x, y] : polyline_points(flat)) EXPECT_NEAR(y, box.top + box.height / 2, kPixel);

  Plot single;
  single.series = {series({3}, {7}, PlotSeries::Style::LineAndPoints), series({}, {})};
  const std::string one = format_svg_plot(single);
  EXPECT_EQ(python_on_svg(one, "").exit_code, 0);
  const Box b = plot_area(one);
  EXPECT_NEAR(number_attribute(one, "<circle", "cx"), b.left + b.width / 2, kPixel);
  EXPECT_NEAR(number_attribute(one, "<circle", "cy"), b.top + b.height / 2, kPixel);
}

TEST(SvgPlot, EscapesTextAndColours) {
  if (oracle_missing(missing_programs({"/usr/bin/python3"}))) return;
  Plot plot;
  plot.title = "a<b & \"c\" 'd'\x01";
  plot.x_label = "x > y";
  PlotSeries s = series({0, 1}, {0, 1});
  s.label = "</text>";
  s.colour = "red\" onload=\"alert(1)";
  plot.series = {s};
  const CommandResult r =
      python_on_svg(format_svg_plot(plot),
                    "texts = {t.getAttribute(\"class\"): t.firstChild.data\n"
                    "         for t in doc.getElementsByTagName(\"text\")}\n"
                    "print(repr(texts[\"title\"]), repr(texts[\"x-label\"]))\n"
                    "line = doc.getElementsByTagName(\"polyline\")[0]\n"
                    "print(repr(line.getAttribute(\"stroke\")), line.hasAttribute(\"onload\"))\n"
                    "legend = [t.firstChild.data for t in doc.getElementsByTagName(\"g\")[-1]"
                    ".getElementsByTagName(\"text\")]\n"
                    "print(legend)\n");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out,
            "'a<b & \"c\" \\'d\\' ' 'x > y'\n"
            "'red\" onload=\"alert(1)' False\n"
            "['</text>']\n");
}

TEST(SvgPlot, SameInputSameBytes) {
  Plot plot;
  plot.title = "t";
  plot.series = {series({0.1, 0.2, 0.3}, {1.0 / 3, 2.0 / 3, 1}), series({0, 1}, {1, 0})};
  const std::string first = format_svg_plot(plot);
  Plot copy = plot;
  EXPECT_EQ(format_svg_plot(copy), first);
  copy.series[0].y[0] += 0.01;
  EXPECT_NE(format_svg_plot(copy), first);
}

TEST(SvgPlot, PaletteSkipsSeriesWithTheirOwnColourAndLegendListsLabelledOnes) {
  Plot plot;
  plot.series = {series({0, 1}, {0, 1}), series({0, 1}, {1, 0}), series({0, 1}, {1, 1})};
  plot.series[1].colour = "black";
  plot.series[1].label = "second";
  plot.series[2].label = "third";
  const std::string svg = format_svg_plot(plot);
  std::vector<std::string> strokes;
  for (std::size_t at = svg.find("<polyline"); at != std::string::npos;
       at = svg.find("<polyline", at + 1)) {
    strokes.push_back(attribute(svg.substr(at), "<polyline", "stroke"));
  }
  EXPECT_THAT(strokes, ElementsAre("#1f77b4", "black", "#ff7f0e"));
  const std::size_t legend = svg.find("<g class=\"legend\">");
  ASSERT_NE(legend, std::string::npos);
  const std::string entries = svg.substr(legend, svg.find("</g>", legend) - legend);
  EXPECT_THAT(entries, HasSubstr(">second</text>"));
  EXPECT_THAT(entries, HasSubstr(">third</text>"));
  // The group and box lines, then a line sample and a text per entry.
  EXPECT_EQ(std::count(entries.begin(), entries.end(), '\n'), 2 + 2 * 2);
}

TEST(SvgPlot, ClampsPointsFarOutsideForcedLimits) {
  Plot plot;
  plot.y_min = 0;
  plot.y_max = 1;
  plot.series = {series({0, 1, 2}, {0.5, 1e300, -1e300})};
  const auto points = polyline_points(format_svg_plot(plot));
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[1].second, -1e6);
  EXPECT_EQ(points[2].second, 1e6);
}

std::string error_of(const Plot& plot) {
  try {
    format_svg_plot(plot);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(SvgPlot, RejectsInvalidInput) {
  Plot plot;
  plot.title = "T";
  plot.series = {series({0, 1}, {0, 1}), series({0, 1, 2}, {0, 1})};
  plot.series[1].label = "b";
  EXPECT_EQ(error_of(plot), "plot \"T\": series 1 (\"b\"): 3 x values but 2 y values");
  plot.series = {series({0, 1}, {0, std::nan("")})};
  EXPECT_EQ(error_of(plot), "plot \"T\": series 0: point 1 is not finite");
  plot.series = {series({std::numeric_limits<double>::infinity()}, {0})};
  EXPECT_EQ(error_of(plot), "plot \"T\": series 0: point 0 is not finite");
  plot.series = {series({-1e308, 1e308}, {0, 1})};
  EXPECT_EQ(error_of(plot), "plot \"T\": the x range is too wide or too narrow to draw");

  Plot limits;
  limits.x_min = 2;
  limits.x_max = 2;
  EXPECT_EQ(error_of(limits), "plot: the x maximum must exceed the minimum");
  limits.x_max.reset();
  limits.y_max = std::nan("");
  EXPECT_EQ(error_of(limits), "plot: the y limit is not finite");

  Plot tiny;
  tiny.width = 60;
  EXPECT_EQ(error_of(tiny), "plot: 60 x 420 pixels leave no room for the plot area");
}

}  // namespace
}  // namespace lasyn

namespace lasyn {
namespace {

// The y of the legend's box.
double legend_top(const std::string& svg) {
  const std::size_t at = svg.find("y=\"", svg.find("<g class=\"legend\">"));
  return std::stod(svg.substr(at + 3));
}

TEST(SvgPlot, TheLegendGoesBelowWhenAsked) {
  Plot plot;
  PlotSeries rising;
  rising.label = "rising";
  rising.x = {0, 1, 2};
  rising.y = {0, 0.5, 1};
  plot.series.push_back(rising);
  const double top = legend_top(format_svg_plot(plot));
  plot.legend_below = true;
  const double below = legend_top(format_svg_plot(plot));
  EXPECT_GT(below, top + plot.height / 2.0);
}

}  // namespace
}  // namespace lasyn
