#include "render/rig/geodesic_distance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "core/error.hpp"

namespace lasyn {
namespace {

struct Grid {
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3i> triangles;
};

// An nx x ny grid of spacing h mapped through `place`, each cell split along a diagonal.
template <typename Place>
Grid grid(int nx, int ny, Place place, bool wrap_x = false) {
  Grid g;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) g.positions.push_back(place(i, j));
  }
  const int cells_x = wrap_x ? nx : nx - 1;
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i < cells_x; ++i) {
      const int a = j * nx + i, b = j * nx + (i + 1) % nx, c = a + nx, d = b + nx;
      g.triangles.push_back({a, b, d});
      g.triangles.push_back({a, d, c});
    }
  }
  return g;
}

TEST(SurfaceGraph, PlanarDistancesAreNearEuclidean) {
  const Grid g =
      grid(41, 41, [](int i, int j) { return Eigen::Vector3f(0.25f * i, 0.25f * j, 0); });
  const SurfaceGraph graph(g.positions, g.triangles, {});
  const int centre = 20 * 41 + 20;
  const std::vector<double> d = graph.distances(centre);
  double worst = 0, sum = 0;
  int count = 0;
  for (std::size_t v = 0; v < d.size(); ++v) {
    const double exact = (g.positions[v] - g.positions[centre]).norm();
    EXPECT_GE(d[v], exact - 1e-6);  // a path is never shorter than the straight line
    if (exact < 1.0) continue;
    worst = std::max(worst, d[v] / exact - 1.0);
    sum += d[v] / exact - 1.0, ++count;
  }
  // Sides and chords give 6 directions on this grid; the widest gap between them (90 to 135
  // degrees) leaves paths up to 1 / cos(22.5 deg) - 1 = 8.2% long. Measured: mean 3.3%.
  std::printf("planar grid: mean excess %.2f%%, worst %.2f%%\n", 100 * sum / count, 100 * worst);
  EXPECT_LT(sum / count, 0.035);
  EXPECT_LT(worst, 0.085);
}

TEST(SurfaceGraph, CylinderDistancesFollowTheArc) {
  const double radius = 5.0;
  const int around = 96;
  const Grid g = grid(
      around, 5,
      [&](int i, int j) {
        const double a = 2 * std::numbers::pi * i / around;
        return Eigen::Vector3f(radius * std::cos(a), radius * std::sin(a), 0.3 * j);
      },
      true);
  const SurfaceGraph graph(g.positions, g.triangles, {});
  const std::vector<double> d = graph.distances(0);
  for (int i = 1; i <= around / 2; i += 7) {
    const double arc = radius * 2 * std::numbers::pi * i / around;
    EXPECT_NEAR(d[i], arc, 0.01 * arc) << i;  // the chord polygon is 0.02% short of the circle
  }
}

TEST(SurfaceGraph, SubsetForcesPathsAroundASlit) {
  // A 21 x 21 unit grid; the middle row's vertices x in [3, 17] are removed from the subset,
  // so crossing from just below to just above must go round an end.
  const Grid g = grid(21, 21, [](int i, int j) { return Eigen::Vector3f(i, j, 0); });
  std::vector<bool> members(g.positions.size(), true);
  for (int i = 3; i <= 17; ++i) members[10 * 21 + i] = false;
  const SurfaceGraph graph(g.positions, g.triangles, members);
  const std::vector<double> d = graph.distances(9 * 21 + 10);  // (10, 9), below the slit
  EXPECT_GT(d[11 * 21 + 10], 14.0);          // (10, 11): 2 apart in the plane, >= 2 * sqrt(8^2 + 1)
  EXPECT_TRUE(std::isinf(d[10 * 21 + 10]));  // outside the subset
  EXPECT_NEAR(d[9 * 21 + 12], 2.0, 1e-9);
  // With a limit, farther vertices stay unreached.
  const std::vector<double> near = graph.distances(9 * 21 + 10, 3.0);
  EXPECT_TRUE(std::isinf(near[11 * 21 + 10]));
  EXPECT_NEAR(near[9 * 21 + 12], 2.0, 1e-9);
}

TEST(SurfaceGraph, RejectsBadInput) {
  const Grid g = grid(3, 3, [](int i, int j) { return Eigen::Vector3f(i, j, 0); });
  EXPECT_THROW(SurfaceGraph(g.positions, g.triangles, std::vector<bool>(2, true)), Error);
  std::vector<Eigen::Vector3i> bad = g.triangles;
  bad[0][1] = 99;
  EXPECT_THROW(SurfaceGraph(g.positions, bad, {}), Error);
  const SurfaceGraph graph(g.positions, g.triangles, {});
  EXPECT_THROW(graph.distances(9), Error);
  EXPECT_THROW(graph.distances(-1), Error);
}

}  // namespace
}  // namespace lasyn
