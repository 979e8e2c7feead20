#pragma once

// Point sets a little off another: the marker layouts of "another face" in the rig's tests.
#include <Eigen/Core>
#include <cstdint>

#include "core/rng.hpp"

namespace lasyn::testing_support {

// `points` with Gaussian noise of standard deviation `sd` on every coordinate, seeded.
inline Eigen::Matrix3Xd jitter(const Eigen::Matrix3Xd& points, double sd, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::Matrix3Xd result = points;
  for (Eigen::Index i = 0; i < result.size(); ++i) result.data()[i] += rng.normal(0, sd);
  return result;
}

}  // namespace lasyn::testing_support
