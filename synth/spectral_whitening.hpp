#pragma once

#include <span>
#include <vector>

namespace lasyn {

// The signal through a short-time linear-prediction inverse filter, which flattens its
// spectral envelope (formants and tilt) while keeping its fine structure: periodic speech
// stays periodic, while breath noise shaped by the vocal tract becomes nearly white.
std::vector<float> whiten(std::span<const float> samples, double sample_rate);

}  // namespace lasyn
