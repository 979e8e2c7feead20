#pragma once

#include <cstdint>

namespace lasyn {

// Rays cast by a render, by kind: camera rays; shadow rays toward light samples; ambient
// occlusion rays; shadow rays along BSDF-sampled specular directions that hit a light.
struct RayCounts {
  std::uint64_t primary = 0, shadow = 0, ambient = 0, specular = 0;
  std::uint64_t total() const { return primary + shadow + ambient + specular; }
  RayCounts& operator+=(const RayCounts& other) {
    primary += other.primary;
    shadow += other.shadow;
    ambient += other.ambient;
    specular += other.specular;
    return *this;
  }
};

}  // namespace lasyn
