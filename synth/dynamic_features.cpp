#include "synth/dynamic_features.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.hpp"

namespace lasyn {

const std::vector<DeltaWindow>& hts_windows() {
  static const std::vector<DeltaWindow> windows = {{{1.0}}, {{-0.5, 0.0, 0.5}}, {{1.0, -2.0, 1.0}}};
  return windows;
}

Eigen::MatrixXd append_dynamic_features(const Eigen::MatrixXd& statics,
                                        const std::vector<DeltaWindow>& windows) {
  for (std::size_t w = 0; w < windows.size(); ++w) {
    if (windows[w].coefficients.size() % 2 == 0) {
      throw Error(fmt::format("dynamic features: window {} has {} coefficients, not an odd count",
                              w + 1, windows[w].coefficients.size()));
    }
  }
  const Eigen::Index frames = statics.rows();
  const Eigen::Index d = statics.cols();
  Eigen::MatrixXd result =
      Eigen::MatrixXd::Zero(frames, d * static_cast<Eigen::Index>(windows.size()));
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const std::vector<double>& coefficients = windows[w].coefficients;
    const int left = windows[w].left();
    auto block = result.middleCols(static_cast<Eigen::Index>(w) * d, d);
    for (Eigen::Index t = 0; t < frames; ++t) {
      for (int j = 0; j < static_cast<int>(coefficients.size()); ++j) {
        const Eigen::Index source = std::clamp<Eigen::Index>(t + j - left, 0, frames - 1);
        block.row(t) += coefficients[static_cast<std::size_t>(j)] * statics.row(source);
      }
    }
  }
  return result;
}

}  // namespace lasyn
