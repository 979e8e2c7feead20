#include "render/raytracer/integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "render/raytracer/renderer.hpp"
#include "tests/unit/render/raytracer/raytracer_test_scenes.hpp"

namespace lasyn {
namespace {

double mean_red(const FrameBuffers& image) {
  double sum = 0.0;
  for (const Eigen::Vector3f& p : image.beauty) sum += p.x();
  return sum / static_cast<double>(image.pixels());
}

std::vector<std::int8_t> no_regions(const AvatarMesh& mesh) {
  return std::vector<std::int8_t>(mesh.vertex_count(), -1);
}

TEST(Integrator, LambertianPlaneUnderARectangleLightMatchesTheFormFactor) {
  // L_o = rho L F for a Lambertian point below a parallel rectangle of radiance L. The camera
  // sees only ~1 cm of the plane around the point under the light's centre.
  const double a = 15.0, b = 10.0, h = 12.0, rho = 0.8, radiance = 3.0;
  RendererOptions scene = test::empty_scene(16, 16, 60.0, 1.0);
  AreaLightOptions light;
  light.name = "overhead";
  light.position = {0.0, 0.0, h};
  light.look_at = {0.0, 0.0, 0.0};
  light.width = 2 * a;
  light.height = 2 * b;
  light.intensity = radiance;
  scene.lights = {light};
  const AvatarMesh plane =
      test::plane_mesh(50.0f, 0.0f, 4, Material::Cloth, Eigen::Vector3f::Constant(rho));
  const Renderer renderer(scene, plane, no_regions(plane));
  const double expected = rho * radiance * test::parallel_rectangle_form_factor(a, b, h);
  EXPECT_NEAR(mean_red(renderer.render(16, 0).buffers), expected, 0.01 * expected);
}

TEST(Integrator, AmbientOcclusionOfAnOpenPlaneIsOne) {
  RendererOptions scene = test::empty_scene(24, 16, 30.0, 40.0);
  scene.environment = {1.0, 1.0, 1.0};
  const AvatarMesh plane =
      test::plane_mesh(100.0f, 0.0f, 2, Material::Cloth, Eigen::Vector3f::Constant(0.5f));
  const FrameBuffers image = Renderer(scene, plane, no_regions(plane)).render(4, 0).buffers;
  for (const Eigen::Vector3f& p : image.beauty) ASSERT_NEAR(p.x(), 0.5f, 1e-5f);
}

TEST(Integrator, AmbientOcclusionInsideAnOpenBoxIsTheFormFactorOfTheOpening) {
  // From the centre of the floor, the sky is seen through the square opening only: the AO is
  // the form factor to it (the rays are long enough to reach the walls' far corners).
  const float half = 2.0f, depth = 4.0f;
  ASSERT_GT(kAmbientDistance, std::sqrt(2 * half * half + depth * depth));
  RendererOptions scene = test::empty_scene(16, 16, 40.0, 1.0);
  scene.environment = {1.0, 1.0, 1.0};
  const AvatarMesh box = test::open_box_mesh(half, depth, Material::Cloth, Eigen::Vector3f::Ones());
  const double expected = test::parallel_rectangle_form_factor(half, half, depth);
  ASSERT_LT(expected, 0.5);
  EXPECT_NEAR(mean_red(Renderer(scene, box, no_regions(box)).render(16, 0).buffers), expected,
              0.02 * expected);
}

// Inside a closed Lambertian sphere of radius R and albedo rho, the form factor from any point
// to any patch dA is dA / (4 R^2), so each bounce spreads what the walls reflect evenly: with a
// light of power P inside, the irradiance after k bounces is E_k = rho^(k-1) rho P / (4 pi R^2)
// everywhere, and the light of bounces 1..N leaving a wall is (rho / pi) sum_k E_k.
struct LitSphere {
  static constexpr double kRadius = 4.0, kAlbedo = 0.5, kSide = 2.0, kRadiance = 5.0;
  RendererOptions scene = test::empty_scene(32, 32, 1.0, 30.0);
  AvatarMesh sphere;

  explicit LitSphere(Material material)
      : sphere(test::sphere_mesh(Eigen::Vector3f::Zero(), static_cast<float>(kRadius), 64, 128,
                                 material, Eigen::Vector3f::Constant(kAlbedo))) {
    // The camera, at z = 1, looks at the +z wall; the light, at z = -1, faces -z (one-sided),
    // so every pixel sees a wall that the light does not reach directly.
    scene.camera.look_at = {0.0, 0.0, 4.0};
    AreaLightOptions light;
    light.name = "inside";
    light.position = {0.0, 0.0, -1.0};
    light.look_at = {0.0, 0.0, -4.0};
    light.width = light.height = kSide;
    light.intensity = kRadiance;
    scene.lights = {light};
  }

  double bounced_radiance(int bounces) const {
    const double power = std::numbers::pi * kRadiance * kSide * kSide;
    const double first = kAlbedo * power / (4 * std::numbers::pi * kRadius * kRadius);
    double sum = 0.0;
    for (int k = 0; k < bounces; ++k) sum += std::pow(kAlbedo, k);
    return kAlbedo / std::numbers::pi * first * sum;
  }

  double render(IndirectLight indirect) const {
    RendererOptions options = scene;
    options.indirect = indirect;
    return mean_red(Renderer(options, sphere, no_regions(sphere)).render(64, 0).buffers);
  }
};

TEST(Integrator, BouncesInsideAClosedSphereMatchTheUniformFormFactor) {
  ASSERT_LT(2 * LitSphere::kRadius, kAmbientDistance);  // every bounce ray meets the wall
  const LitSphere mouth(Material::MouthCavity);
  EXPECT_EQ(mouth.render({0, IndirectMaterials::Mouth}), 0.0);
  for (const int bounces : {1, 3}) {
    const double expected = mouth.bounced_radiance(bounces);
    EXPECT_NEAR(mouth.render({bounces, IndirectMaterials::Mouth}), expected, 0.01 * expected)
        << bounces << " bounces";
  }
  // Cloth is no mouth material: it gathers bounced light only when all surfaces do.
  const LitSphere cloth(Material::Cloth);
  EXPECT_EQ(cloth.render({3, IndirectMaterials::Mouth}), 0.0);
  const double expected = cloth.bounced_radiance(3);
  EXPECT_NEAR(cloth.render({3, IndirectMaterials::All}), expected, 0.01 * expected);
}

TEST(Integrator, WithoutBouncesTheAmbientTermIsAmbientOcclusion) {
  // Where a surface gathers no bounced light its pixels are those of ambient occlusion alone;
  // where it does, the box's walls add their light to what the opening lets through.
  RendererOptions scene = test::empty_scene(16, 16, 40.0, 1.0);
  scene.environment = {1.0, 1.0, 1.0};
  const AvatarMesh box =
      test::open_box_mesh(2.0f, 4.0f, Material::Cloth, Eigen::Vector3f::Constant(0.8f));
  scene.indirect = {0, IndirectMaterials::Mouth};
  const FrameBuffers occlusion = Renderer(scene, box, no_regions(box)).render(16, 0).buffers;
  scene.indirect = {2, IndirectMaterials::Mouth};
  const FrameBuffers mouth = Renderer(scene, box, no_regions(box)).render(16, 0).buffers;
  for (std::size_t i = 0; i < occlusion.pixels(); ++i) {
    ASSERT_EQ(occlusion.beauty[i], mouth.beauty[i]) << "pixel " << i;
  }
  scene.indirect = {2, IndirectMaterials::All};
  const FrameBuffers all = Renderer(scene, box, no_regions(box)).render(16, 0).buffers;
  EXPECT_GT(mean_red(all), 1.5 * mean_red(occlusion));  // measured 1.82
}

TEST(Integrator, BackgroundShowsWhereRaysMiss) {
  RendererOptions scene = test::empty_scene(8, 8, 30.0, 10.0);
  scene.background = {0.2, 0.3, 0.4};
  // A plane behind the camera: nothing is hit.
  const AvatarMesh plane =
      test::plane_mesh(10.0f, 50.0f, 1, Material::Cloth, Eigen::Vector3f::Ones());
  const FrameBuffers image = Renderer(scene, plane, no_regions(plane)).render(2, 0).buffers;
  for (std::size_t i = 0; i < image.pixels(); ++i) {
    ASSERT_TRUE(image.beauty[i].isApprox(Eigen::Vector3f(0.2f, 0.3f, 0.4f)));
    ASSERT_TRUE(std::isinf(image.depth[i]));
    ASSERT_EQ(image.region[i], -1);
    ASSERT_EQ(image.albedo[i], Eigen::Vector3f::Zero());
  }
}

}  // namespace
}  // namespace lasyn
