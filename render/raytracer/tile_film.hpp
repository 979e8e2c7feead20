#pragma once

#include <Eigen/Core>
#include <vector>

namespace lasyn {

// Filtered accumulation of one tile's samples. A sample reaches every pixel whose centre lies
// within the filter radius, including pixels of neighbouring tiles, so the tile keeps its own
// buffer of weighted sums covering the tile plus an apron of ceil(radius - 0.5) pixels. Tiles
// are rendered in parallel into their own TileFilms and merged into the image one after
// another in tile order: each pixel's floating-point sum is then formed in the same order
// whatever the thread count.
class TileFilm {
 public:
  // The tile covers pixels [x0, x1) x [y0, y1).
  TileFilm(int x0, int y0, int x1, int y1);

  // A radiance sample taken at `offset` in [0, 1)^2 within pixel (x, y) of the tile. The
  // offset is kept apart from the pixel so that float rounding of x + offset cannot move the
  // sample into another pixel's footprint.
  void splat(int x, int y, const Eigen::Vector2f& offset, const Eigen::Vector3f& radiance);

  // Adds the weighted sums into whole-image buffers of width x height (pixels off the image
  // are dropped: the normalisation by the weight sum accounts for the missing neighbours).
  void merge_into(int width, int height, std::vector<Eigen::Vector3f>& weighted_sum,
                  std::vector<float>& weight_sum) const;

 private:
  int x0_, y0_, width_, height_;       // of the buffer, apron included
  std::vector<Eigen::Vector4f> sums_;  // rgb * w, w
};

}  // namespace lasyn
