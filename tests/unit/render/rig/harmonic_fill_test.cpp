#include "render/rig/harmonic_fill.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace lasyn {
namespace {

// An n x n vertex grid in the plane z = 0, vertex (i, j) at (i + shear j, pitch j), each cell
// split along one diagonal. Unsheared and at unit pitch its angles are 45 and 90 degrees; with a
// shear, every other triangle is obtuse.
struct Grid {
  int n;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3i> triangles;
  int at(int i, int j) const { return j * n + i; }
  bool border(int v) const {
    const int i = v % n, j = v / n;
    return i == 0 || j == 0 || i == n - 1 || j == n - 1;
  }
};

Grid grid(int n, float shear = 0, float pitch = 1) {
  Grid g{n, {}, {}};
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) g.positions.emplace_back(i + shear * j, pitch * j, 0);
  }
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      g.triangles.emplace_back(g.at(i, j), g.at(i + 1, j), g.at(i + 1, j + 1));
      g.triangles.emplace_back(g.at(i, j), g.at(i + 1, j + 1), g.at(i, j + 1));
    }
  }
  return g;
}

std::vector<FillRole> border_pinned(const Grid& g) {
  std::vector<FillRole> roles(g.positions.size());
  for (std::size_t v = 0; v < roles.size(); ++v) {
    roles[v] = g.border(static_cast<int>(v)) ? FillRole::Pinned : FillRole::Free;
  }
  return roles;
}

// Cotangent weights reproduce linear functions on a planar mesh (none is clamped on this grid:
// its angles are 45 and 90 degrees), so pinning the border to two linear functions fills the
// inside with them exactly.
TEST(HarmonicFill, ReproducesLinearFunctionsOnAPlane) {
  const Grid g = grid(12);
  Eigen::MatrixXd values = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(g.positions.size()), 2);
  const auto truth = [&](int v, int column) {
    const Eigen::Vector3f& p = g.positions[v];
    return column == 0 ? 2.0 * p.x() - p.y() + 3.0 : -0.5 * p.y();
  };
  for (int v = 0; v < static_cast<int>(g.positions.size()); ++v) {
    if (g.border(v)) values(v, 0) = truth(v, 0), values(v, 1) = truth(v, 1);
  }
  harmonic_fill(g.positions, g.triangles, border_pinned(g), values);
  for (int v = 0; v < static_cast<int>(g.positions.size()); ++v) {
    EXPECT_NEAR(values(v, 0), truth(v, 0), 1e-6) << v;
    EXPECT_NEAR(values(v, 1), truth(v, 1), 1e-6) << v;
  }
}

// On a mesh of obtuse triangles (some cotangent weights negative, and clamped) every filled
// value is still a convex combination of its neighbours', so it stays within the pinned range:
// here 0 on the border and 1 at the centre. Unclamped, the weights undershoot 0 by 0.007 here.
TEST(HarmonicFill, StaysWithinThePinnedValues) {
  const Grid g = grid(9, 0.9f, 0.3f);
  std::vector<FillRole> roles = border_pinned(g);
  Eigen::MatrixXd values = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(g.positions.size()), 1);
  const int centre = g.at(4, 4);
  roles[centre] = FillRole::Pinned, values(centre, 0) = 1.0;
  harmonic_fill(g.positions, g.triangles, roles, values);
  for (int v = 0; v < static_cast<int>(g.positions.size()); ++v) {
    EXPECT_GE(values(v, 0), 0.0) << v;
    EXPECT_LE(values(v, 0), 1.0) << v;
  }
}

// An opening is a free boundary: with the row j = 0 pinned to 1 and nothing else pinned, the
// whole connected sheet takes the value 1 (no decay towards its unpinned edges), and triangles
// touching an Outside vertex carry nothing, so a strip cut off by an Outside row settles at 0.
TEST(HarmonicFill, OpenBoundariesAndOutsideVertices) {
  const Grid g = grid(8);
  std::vector<FillRole> roles(g.positions.size(), FillRole::Free);
  Eigen::MatrixXd values = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(g.positions.size()), 1);
  for (int i = 0; i < g.n; ++i) {
    roles[g.at(i, 0)] = FillRole::Pinned, values(g.at(i, 0), 0) = 1.0;
    roles[g.at(i, 4)] = FillRole::Outside;
  }
  harmonic_fill(g.positions, g.triangles, roles, values);
  for (int j = 1; j < g.n; ++j) {
    for (int i = 0; i < g.n; ++i) {
      if (j == 4) continue;
      EXPECT_NEAR(values(g.at(i, j), 0), j < 4 ? 1.0 : 0.0, 1e-6) << i << "," << j;
    }
  }
}

TEST(HarmonicFill, SizesMustAgree) {
  const Grid g = grid(4);
  Eigen::MatrixXd values = Eigen::MatrixXd::Zero(3, 1);
  EXPECT_THROW(harmonic_fill(g.positions, g.triangles, border_pinned(g), values), Error);
}

}  // namespace
}  // namespace lasyn
