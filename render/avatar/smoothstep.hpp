#pragma once

#include <algorithm>

namespace lasyn {

// The cubic Hermite ease from 0 at e0 to 1 at e1 (either order), flat beyond both: how the
// procedural head blends one region into the next without a visible edge.
inline float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

}  // namespace lasyn
