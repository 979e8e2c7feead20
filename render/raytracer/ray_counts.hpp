#pragma once

#include <cstdint>

namespace lasyn {

// Rays cast by a render, by kind: camera rays; shadow rays toward light samples; ambient
// occlusion rays; shadow rays along BSDF-sampled specular directions that hit a light;
// ambient rays that look for the surface they meet, for a bounce of indirect light (nearest
// hit within the ambient distance instead of any hit).
struct RayCounts {
  std::uint64_t primary = 0, shadow = 0, ambient = 0, specular = 0, indirect = 0;
  std::uint64_t total() const { return primary + shadow + ambient + specular + indirect; }
  RayCounts& operator+=(const RayCounts& other) {
    primary += other.primary;
    shadow += other.shadow;
    ambient += other.ambient;
    specular += other.specular;
    indirect += other.indirect;
    return *this;
  }
};

}  // namespace lasyn
