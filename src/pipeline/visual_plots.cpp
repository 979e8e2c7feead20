#include "pipeline/visual_plots.hpp"

#include <string>

#include "pipeline/visual_segments.hpp"

namespace lasyn {
namespace {

std::vector<double> component_numbers(Eigen::Index count) {
  std::vector<double> k;
  for (Eigen::Index i = 1; i <= count; ++i) k.push_back(static_cast<double>(i));
  return k;
}

}  // namespace

Plot pca_contribution_plot(const VisualPrepareResult& r) {
  Plot plot;
  plot.title = "Cumulative contribution of the principal components";
  plot.x_label = "number of components";
  plot.y_label = "variance explained (%)";
  plot.integer_x_ticks = true;
  plot.y_max = 100;
  PlotSeries series;
  series.x = component_numbers(r.cumulative_contribution.size());
  for (const double c : r.cumulative_contribution) series.y.push_back(100 * c);
  plot.series.push_back(series);
  return plot;
}

Plot pca_rmse_plot(const VisualPrepareResult& r) {
  Plot plot;
  plot.title = "Reconstruction error against components kept";
  plot.x_label = "number of components";
  plot.y_label = "RMSE (cm)";
  plot.integer_x_ticks = true;
  plot.y_min = 0;
  PlotSeries series;
  series.x = component_numbers(r.rmse.size());
  series.y.assign(r.rmse.begin(), r.rmse.end());
  plot.series.push_back(series);
  return plot;
}

Plot cluster_plot(const Eigen::MatrixXd& scores, const std::vector<int>& classes) {
  Plot plot;
  plot.title = "Frames on the first two principal components";
  plot.x_label = "PC 1 (cm)";
  plot.y_label = scores.cols() > 1 ? "PC 2 (cm)" : "frame";
  static const char* const kColours[] = {"#4c72b0", "#55a868", "#c44e52"};
  for (int c = 0; c < 3; ++c) {
    PlotSeries series;
    series.label = std::string(kVisualClassNames[c]);
    series.style = PlotSeries::Style::Points;
    series.colour = kColours[c];
    plot.series.push_back(series);
  }
  const std::size_t step = std::max<std::size_t>(1, classes.size() / kClusterPlotPoints + 1);
  for (std::size_t t = 0; t < classes.size(); t += step) {
    PlotSeries& series = plot.series[classes[t]];
    const auto row = static_cast<Eigen::Index>(t);
    series.x.push_back(scores(row, 0));
    series.y.push_back(scores.cols() > 1 ? scores(row, 1) : static_cast<double>(t));
  }
  return plot;
}

}  // namespace lasyn
