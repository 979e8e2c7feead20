#include "render/avatar/head_skin.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "core/parallel.hpp"
#include "render/avatar/head_smoothing.hpp"

namespace lasyn {
namespace {

constexpr float kCoarse = 0.7f;

std::vector<float> graded_axis(float from, float to, const std::function<float(float)>& step) {
  std::vector<float> nodes;
  for (float t = from; t < to; t += step(t)) nodes.push_back(t);
  nodes.push_back(to);
  return nodes;
}

// Fine inside [low, high], growing linearly to kCoarse over `ramp` cm outside.
float banded(float t, float fine, float low, float high, float ramp) {
  const float outside = std::max({low - t, t - high, 0.0f});
  return std::min(fine + (kCoarse - fine) * outside / ramp, kCoarse);
}

RectilinearField sample(const HeadShapeField& field, const HeadParameters& p) {
  const float h = static_cast<float>(p.grid_spacing);
  const float half_width = 0.5f * static_cast<float>(p.shoulder_width) + 1.5f;
  const float top = static_cast<float>(p.crown_height + p.hair_thickness) + 1.5f;
  RectilinearField f;
  f.xs = graded_axis(-half_width, half_width,
                     [&](float x) { return banded(x, h, -9.5f, 9.5f, 6.0f); });
  f.ys = graded_axis(-34.5f, top, [&](float y) {
    const float lips = 0.075f + 0.6f * std::max(std::abs(y - lip_line_y(0) + 0.05f) - 0.5f, 0.0f);
    return std::min(banded(y, h, -13.0f, 100.0f, 8.0f), lips);
  });
  f.zs = graded_axis(-12.5f, 14.5f, [&](float) { return h; });
  f.values.resize(f.xs.size() * f.ys.size() * f.zs.size());
  parallel_for(f.zs.size(), [&](std::size_t k) {
    for (std::size_t j = 0; j < f.ys.size(); ++j) {
      for (std::size_t i = 0; i < f.xs.size(); ++i) {
        f.values[f.index(i, j, k)] = field(Eigen::Vector3f(f.xs[i], f.ys[j], f.zs[k]));
      }
    }
  });
  return f;
}

}  // namespace

TriangleMesh build_skin_surface(const HeadShapeField& field, const HeadParameters& p) {
  TriangleMesh skin = largest_component(marching_cubes(sample(field, p)));
  taubin_smooth(skin, 6);
  return skin;
}

}  // namespace lasyn
