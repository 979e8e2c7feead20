#include "render/raytracer/reconstruction_filter.hpp"

#include <cmath>
#include <numbers>

namespace lasyn {

float filter_weight(float offset) {
  if (std::abs(offset) >= kFilterRadius) return 0.0f;
  const float phase = 2.0f * std::numbers::pi_v<float> * (offset / (2.0f * kFilterRadius) + 0.5f);
  return 0.35875f - 0.48829f * std::cos(phase) + 0.14128f * std::cos(2.0f * phase) -
         0.01168f * std::cos(3.0f * phase);
}

}  // namespace lasyn
