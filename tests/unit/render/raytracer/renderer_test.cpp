#include "render/raytracer/renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "tests/unit/render/raytracer/raytracer_test_scenes.hpp"

namespace lasyn {
namespace {

// A skin-coloured sphere in front of a cloth backdrop, under the default three-point rig.
struct SphereScene {
  RendererOptions scene;
  AvatarMesh mesh;
  std::vector<std::int8_t> regions;

  SphereScene(int width, int height) {
    scene = test::empty_scene(width, height, 40.0, 30.0);
    scene.lights = test::default_rig();
    scene.environment = {0.10, 0.10, 0.11};
    scene.background = {0.18, 0.19, 0.21};
    mesh = test::sphere_mesh(Eigen::Vector3f::Zero(), 5.0f, 24, 48, Material::Skin,
                             Eigen::Vector3f(0.6f, 0.45f, 0.38f));
    const AvatarMesh backdrop =
        test::plane_mesh(40.0f, -15.0f, 2, Material::Cloth, Eigen::Vector3f::Constant(0.3f));
    append(backdrop);
    for (const Eigen::Vector3f& p : mesh.positions) regions.push_back(p.x() > 0.0f ? 3 : 1);
  }

  void append(const AvatarMesh& other) {
    const int base = static_cast<int>(mesh.vertex_count());
    for (std::size_t v = 0; v < other.vertex_count(); ++v) {
      mesh.positions.push_back(other.positions[v]);
      mesh.albedo.push_back(other.albedo[v]);
      mesh.parts.push_back(other.parts[v]);
      mesh.head_weight.push_back(other.head_weight[v]);
    }
    for (std::size_t t = 0; t < other.triangle_count(); ++t) {
      mesh.triangles.push_back(other.triangles[t] + Eigen::Vector3i::Constant(base));
      mesh.materials.push_back(other.materials[t]);
    }
  }

  // The sphere squashed and shifted: a frame far from the rest pose.
  std::vector<Eigen::Vector3f> deformed() const {
    std::vector<Eigen::Vector3f> positions = mesh.positions;
    for (Eigen::Vector3f& p : positions) {
      if (p.z() > -14.0f)
        p = Eigen::Vector3f(1.2f * p.x() + 1.0f, 0.8f * p.y(), p.z() + 0.3f * std::sin(p.x()));
    }
    return positions;
  }
};

void expect_identical(const FrameBuffers& a, const FrameBuffers& b) {
  ASSERT_EQ(a.pixels(), b.pixels());
  for (std::size_t i = 0; i < a.pixels(); ++i) {
    ASSERT_EQ(a.beauty[i], b.beauty[i]) << "pixel " << i;
    ASSERT_EQ(a.albedo[i], b.albedo[i]) << "pixel " << i;
    ASSERT_EQ(a.normal[i], b.normal[i]) << "pixel " << i;
    ASSERT_EQ(a.depth[i], b.depth[i]) << "pixel " << i;
    ASSERT_EQ(a.region[i], b.region[i]) << "pixel " << i;
  }
}

TEST(Renderer, RefitAndRebuildGiveIdenticalPixels) {
  const SphereScene s(48, 36);
  RendererOptions rebuilt = s.scene;
  rebuilt.update = GeometryUpdate::Rebuild;
  Renderer refit(s.scene, s.mesh, s.regions);
  Renderer rebuild(rebuilt, s.mesh, s.regions);
  refit.set_positions(s.deformed());
  rebuild.set_positions(s.deformed());
  expect_identical(refit.render(4, 2).buffers, rebuild.render(4, 2).buffers);
}

TEST(Renderer, SamePixelsForAnyThreadCountAndAcrossRenders) {
  const SphereScene s(48, 36);
  const Renderer renderer(s.scene, s.mesh, s.regions);
  FrameBuffers one, two;
  {
    const ThreadLimit limit(1);
    one = renderer.render(4, 5).buffers;
  }
  {
    const ThreadLimit limit(2);
    two = renderer.render(4, 5).buffers;
  }
  expect_identical(one, two);
  expect_identical(one, renderer.render(4, 5).buffers);
  // Another frame samples differently.
  const FrameBuffers other = renderer.render(4, 6).buffers;
  int differing = 0;
  for (std::size_t i = 0; i < one.pixels(); ++i) differing += one.beauty[i] != other.beauty[i];
  EXPECT_GT(differing, static_cast<int>(one.pixels() / 4));
}

TEST(Renderer, BouncedLightIsTheSameForAnyThreadCount) {
  SphereScene s(32, 24);
  s.scene.indirect = {3, IndirectMaterials::All};
  const Renderer renderer(s.scene, s.mesh, s.regions);
  RenderedFrame one, two;
  {
    const ThreadLimit limit(1);
    one = renderer.render(4, 5);
  }
  {
    const ThreadLimit limit(2);
    two = renderer.render(4, 5);
  }
  expect_identical(one.buffers, two.buffers);
  EXPECT_EQ(one.rays.indirect, two.rays.indirect);
  // The sphere's bounce rays reach the backdrop beneath it.
  EXPECT_GT(one.rays.indirect, 0u);
  EXPECT_LE(one.rays.indirect, 3 * one.rays.primary);
}

TEST(Renderer, RayCountsFollowSamplesAndPixels) {
  // A matte plane filling the view with all lights in front of it: every camera ray hits,
  // and casts one AO ray and one shadow ray per light; matte surfaces cast no specular rays.
  RendererOptions scene = test::empty_scene(20, 12, 30.0, 30.0);
  scene.environment = {0.1, 0.1, 0.1};
  for (AreaLightOptions light : test::default_rig()) {
    light.position.z() = std::abs(light.position.z());
    light.look_at = Eigen::Vector3d::Zero();
    scene.lights.push_back(light);
  }
  const AvatarMesh plane =
      test::plane_mesh(200.0f, 0.0f, 2, Material::Cloth, Eigen::Vector3f::Constant(0.5f));
  const Renderer renderer(scene, plane, std::vector<std::int8_t>(plane.vertex_count(), -1));
  const RayCounts counts = renderer.render(9, 0).rays;
  const std::uint64_t primary = 9 * 20 * 12;
  EXPECT_EQ(counts.primary, primary);
  EXPECT_EQ(counts.ambient, primary);
  EXPECT_EQ(counts.shadow, 3 * primary);
  EXPECT_EQ(counts.specular, 0u);
  EXPECT_EQ(counts.indirect, 0u);  // cloth gathers no bounced light by default
  EXPECT_EQ(counts.total(), 5 * primary);
}

TEST(Renderer, SkinCastsSpecularRaysOnlyWhenTheyReachALight) {
  const SphereScene s(32, 24);
  const Renderer renderer(s.scene, s.mesh, s.regions);
  const RayCounts counts = renderer.render(4, 0).rays;
  EXPECT_EQ(counts.primary, 4u * 32 * 24);
  EXPECT_GT(counts.specular, 0u);
  EXPECT_LT(counts.specular, counts.primary);
  EXPECT_LE(counts.shadow, 3 * counts.primary);
  EXPECT_LE(counts.ambient, counts.primary);
}

TEST(Renderer, SphereSilhouetteHasTheProjectedArea) {
  // A white sphere of radius r at distance d subtends a cone of half-angle asin(r / d): on the
  // image plane a disc of radius tan(asin(r / d)), i.e. r / sqrt(d^2 - r^2).
  const int width = 64, height = 48;
  const double r = 6.0, d = 30.0, fov = 30.0;
  const RendererOptions scene = test::empty_scene(width, height, d, fov);
  const AvatarMesh sphere = test::sphere_mesh(Eigen::Vector3f::Zero(), static_cast<float>(r), 64,
                                              128, Material::Cloth, Eigen::Vector3f::Ones());
  std::vector<std::int8_t> regions;
  for (const Eigen::Vector3f& p : sphere.positions) regions.push_back(p.x() > 0.0f ? 3 : 1);
  const FrameBuffers image = Renderer(scene, sphere, regions).render(16, 0).buffers;
  double coverage = 0.0;
  for (const Eigen::Vector3f& a : image.albedo) coverage += a.x();
  const double pixels_per_unit = height / (2.0 * std::tan(fov / 2.0 * std::numbers::pi / 180.0));
  const double radius = r / std::sqrt(d * d - r * r) * pixels_per_unit;
  EXPECT_NEAR(coverage, std::numbers::pi * radius * radius,
              0.01 * std::numbers::pi * radius * radius);

  const std::size_t centre = image.index(width / 2, height / 2);
  EXPECT_NEAR(image.depth[centre], d - r, 0.02);
  EXPECT_NEAR(image.normal[centre].z(), 1.0f, 0.01f);
  EXPECT_EQ(image.region[image.index(width / 2 + 8, height / 2)], 3);  // image right: +x
  EXPECT_EQ(image.region[image.index(width / 2 - 8, height / 2)], 1);
  EXPECT_TRUE(std::isinf(image.depth[image.index(1, 1)]));
}

TEST(Renderer, DefaultRigExposesSkinAtMidGrey) {
  const SphereScene s(32, 24);
  const FrameBuffers image = Renderer(s.scene, s.mesh, s.regions).render(16, 0).buffers;
  const Eigen::Vector3f centre = image.beauty[image.index(16, 12)];
  const float luminance = 0.2126f * centre.x() + 0.7152f * centre.y() + 0.0722f * centre.z();
  EXPECT_GT(luminance, 0.18f);
  EXPECT_LT(luminance, 0.4f);
}

TEST(Renderer, RejectsBadInput) {
  const SphereScene s(16, 16);
  EXPECT_THROW(Renderer(s.scene, s.mesh, {1, 2, 3}), Error);
  Renderer renderer(s.scene, s.mesh, s.regions);
  EXPECT_THROW(renderer.set_positions({Eigen::Vector3f::Zero()}), Error);
  std::vector<Eigen::Vector3f> bad = s.mesh.positions;
  bad[3].x() = std::nanf("");
  EXPECT_THROW(renderer.set_positions(bad), Error);
  EXPECT_THROW(renderer.render(0, 0), Error);
  RendererOptions dark = s.scene;
  dark.environment = {-1.0, 0.0, 0.0};
  EXPECT_THROW(Renderer(dark, s.mesh, s.regions), Error);
  RendererOptions deep = s.scene;
  deep.indirect.bounces = kMaxIndirectBounces + 1;
  EXPECT_THROW(Renderer(deep, s.mesh, s.regions), Error);
}

}  // namespace
}  // namespace lasyn
