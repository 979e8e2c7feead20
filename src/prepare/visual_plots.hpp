#pragma once

#include <Eigen/Core>
#include <vector>

#include "core/svg_plot.hpp"
#include "prepare/visual_prepare.hpp"

namespace lasyn {

// The pictures of the visual preparation.
// The paper's Figure 3: cumulative contribution (%) of the first 15 principal components.
Plot pca_contribution_plot(const VisualPrepareResult& result);
// The paper's Figure 4: reconstruction RMSE (cm) against the number of components kept.
Plot pca_rmse_plot(const VisualPrepareResult& result);
// The frames on the first two principal components, coloured by visual class (at most
// kClusterPlotPoints of them, evenly spaced, so that the file stays small).
inline constexpr std::size_t kClusterPlotPoints = 6000;
Plot cluster_plot(const Eigen::MatrixXd& scores, const std::vector<int>& classes);

}  // namespace lasyn
