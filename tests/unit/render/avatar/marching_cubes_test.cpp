#include "render/avatar/marching_cubes.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "core/error.hpp"
#include "core/rng.hpp"

namespace lasyn {
namespace {

std::vector<float> axis(float from, float to, int nodes) {
  std::vector<float> a(nodes);
  for (int i = 0; i < nodes; ++i) a[i] = from + (to - from) * i / (nodes - 1);
  return a;
}

// An axis whose spacing grows away from 0, to exercise the rectilinear interpolation.
std::vector<float> graded_axis(float half, int half_nodes) {
  std::vector<float> a;
  for (int i = -half_nodes; i <= half_nodes; ++i) {
    const float u = static_cast<float>(i) / half_nodes;
    a.push_back(half * (0.6f * u + 0.4f * u * std::abs(u)));
  }
  return a;
}

RectilinearField sphere_field(float radius, std::vector<float> xs, std::vector<float> ys,
                              std::vector<float> zs) {
  RectilinearField f{std::move(xs), std::move(ys), std::move(zs), {}};
  f.values.resize(f.xs.size() * f.ys.size() * f.zs.size());
  for (std::size_t k = 0; k < f.zs.size(); ++k) {
    for (std::size_t j = 0; j < f.ys.size(); ++j) {
      for (std::size_t i = 0; i < f.xs.size(); ++i) {
        f.values[f.index(i, j, k)] =
            std::sqrt(f.xs[i] * f.xs[i] + f.ys[j] * f.ys[j] + f.zs[k] * f.zs[k]) - radius;
      }
    }
  }
  return f;
}

// Each directed edge once and its reverse once: closed, manifold and consistently wound.
void expect_closed_and_oriented(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  int bad = 0;
  for (const auto& [edge, count] : directed) {
    if (count != 1 || !directed.contains({edge.second, edge.first})) ++bad;
  }
  EXPECT_EQ(bad, 0);
}

double min_triangle_area(const TriangleMesh& mesh) {
  double smallest = 1e30;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.positions[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.positions[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.positions[t[2]].cast<double>();
    smallest = std::min(smallest, 0.5 * (b - a).cross(c - a).norm());
  }
  return smallest;
}

TEST(MarchingCubes, SphereHasItsAreaAndVolumeAndIsClosed) {
  const float r = 5.0f;
  const TriangleMesh mesh = marching_cubes(
      sphere_field(r, axis(-6, 6, 61), axis(-6.1f, 6.1f, 53), axis(-6.05f, 6.05f, 71)));
  ASSERT_GT(mesh.triangles.size(), 1000u);
  const double pi = std::numbers::pi;
  EXPECT_NEAR(surface_area(mesh), 4 * pi * r * r, 0.01 * 4 * pi * r * r);
  EXPECT_NEAR(signed_volume(mesh), 4.0 / 3.0 * pi * r * r * r, 0.005 * 4.0 / 3.0 * pi * r * r * r);
  for (const Eigen::Vector3f& p : mesh.positions) ASSERT_NEAR(p.norm(), r, 0.02);
  expect_closed_and_oriented(mesh);
  EXPECT_GT(min_triangle_area(mesh), 0.0);
}

TEST(MarchingCubes, GradedGridSphereIsStillRight) {
  const float r = 4.0f;
  const TriangleMesh mesh = marching_cubes(
      sphere_field(r, graded_axis(5, 20), graded_axis(5.2f, 17), graded_axis(5, 25)));
  const double pi = std::numbers::pi;
  EXPECT_NEAR(signed_volume(mesh), 4.0 / 3.0 * pi * r * r * r, 0.01 * 4.0 / 3.0 * pi * r * r * r);
  expect_closed_and_oriented(mesh);
}

TEST(MarchingCubes, RandomFieldWithAmbiguousCellsIsWatertight) {
  // Independent node values make every cell configuration, ambiguous faces included, occur.
  RectilinearField f{axis(0, 1, 14), axis(0, 1, 12), axis(0, 1, 13), {}};
  f.values.resize(14 * 12 * 13);
  Rng rng(7);
  for (std::size_t k = 0; k < 13; ++k) {
    for (std::size_t j = 0; j < 12; ++j) {
      for (std::size_t i = 0; i < 14; ++i) {
        const bool boundary = i == 0 || j == 0 || k == 0 || i == 13 || j == 11 || k == 12;
        f.values[f.index(i, j, k)] = boundary ? 1.0f : static_cast<float>(rng.uniform(-1, 1));
      }
    }
  }
  const TriangleMesh mesh = marching_cubes(f);
  ASSERT_GT(mesh.triangles.size(), 2000u);
  expect_closed_and_oriented(mesh);
  EXPECT_GT(signed_volume(mesh), 0.0);
}

TEST(MarchingCubes, RefusesMalformedFields) {
  RectilinearField f = sphere_field(1, axis(-2, 2, 5), axis(-2, 2, 5), axis(-2, 2, 5));
  f.values.pop_back();
  EXPECT_THROW(marching_cubes(f), Error);
  f = sphere_field(1, axis(-2, 2, 5), axis(-2, 2, 5), axis(-2, 2, 5));
  std::swap(f.ys[1], f.ys[2]);
  EXPECT_THROW(marching_cubes(f), Error);
  f = sphere_field(1, axis(-2, 2, 5), axis(-2, 2, 5), axis(-2, 2, 5));
  f.values[3] = std::nanf("");
  EXPECT_THROW(marching_cubes(f), Error);
}

}  // namespace
}  // namespace lasyn
