#include "prepare/visual_plots.hpp"

#include <string>

#include "face/visual_segments.hpp"

namespace lasyn {
namespace {

// A curve over k = 1, 2, ... components.
Plot component_plot(std::string title, std::string y_label, const Eigen::VectorXd& values) {
  Plot plot;
  plot.title = std::move(title);
  plot.x_label = "number of components";
  plot.y_label = std::move(y_label);
  plot.integer_x_ticks = true;
  PlotSeries series;
  for (Eigen::Index k = 0; k < values.size(); ++k) {
    series.x.push_back(static_cast<double>(k + 1));
    series.y.push_back(values[k]);
  }
  plot.series.push_back(series);
  return plot;
}

}  // namespace

Plot pca_contribution_plot(const VisualPrepareResult& r) {
  Plot plot = component_plot("Cumulative contribution of the principal components",
                             "variance explained (%)", 100 * r.cumulative_contribution);
  plot.y_max = 100;
  return plot;
}

Plot pca_rmse_plot(const VisualPrepareResult& r) {
  Plot plot = component_plot("Reconstruction error against components kept", "RMSE (cm)", r.rmse);
  plot.y_min = 0;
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
