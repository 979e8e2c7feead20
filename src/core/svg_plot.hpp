#pragma once

#include <optional>
#include <string>
#include <vector>

namespace lasyn {

// Small, dependency-free SVG charts for reports (PCA contribution and RMSE curves, cluster
// scatter plots), readable in any browser. The output depends only on the input, byte for
// byte.
struct PlotSeries {
  enum class Style { LineAndPoints, Line, Points };
  std::string label;  // shown in the legend; no legend entry when empty
  std::vector<double> x, y;
  Style style = Style::LineAndPoints;
  std::string colour;  // CSS colour; empty: the next of a fixed palette
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  // Axis ranges; by default the data's range, widened to round tick values.
  std::optional<double> x_min, x_max, y_min, y_max;
  bool integer_x_ticks = false;  // ticks at whole numbers (component counts)
  bool legend_below = false;     // the legend in the lower right corner, not the upper
                                 // (for curves that rise to the top right, as power does)
  int width = 640, height = 420;
};

// Throws Error for a series whose x and y lengths differ or hold non-finite values.
std::string format_svg_plot(const Plot& plot);

}  // namespace lasyn
