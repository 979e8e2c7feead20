#pragma once

#include <Eigen/Core>
#include <vector>

namespace lasyn {

// A regression window over neighbouring frames, as HTS writes it in its .win files:
// coefficients for frames t - left .. t + left (an odd count, centred).
struct DeltaWindow {
  std::vector<double> coefficients;
  int left() const { return static_cast<int>(coefficients.size()) / 2; }
};

// HTS's three windows: static (1), delta (-0.5 0 0.5) and delta-delta (1 -2 1).
const std::vector<DeltaWindow>& hts_windows();

// Applies each window to the T x d statics and concatenates the results: T x (d * windows),
// [static | delta | delta-delta] per frame. Frames beyond either end repeat the edge frame, as
// SPTK's `delta` does.
Eigen::MatrixXd append_dynamic_features(const Eigen::MatrixXd& statics,
                                        const std::vector<DeltaWindow>& windows = hts_windows());

}  // namespace lasyn
