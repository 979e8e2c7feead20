#include "render/raytracer/area_light.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "tests/unit/render/raytracer/raytracer_test_scenes.hpp"

namespace lasyn {
namespace {

AreaLightOptions overhead_light(double width, double height, double distance) {
  AreaLightOptions light;
  light.name = "test";
  light.position = {0.0, 0.0, distance};
  light.look_at = {0.0, 0.0, 0.0};
  light.width = width;
  light.height = height;
  light.intensity = 2.0;
  return light;
}

Eigen::Vector3f uniform_sphere(Rng& rng) {
  const double z = rng.uniform(-1.0, 1.0), phi = rng.uniform(0.0, 2 * std::numbers::pi);
  const double r = std::sqrt(1 - z * z);
  return Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z).cast<float>();
}

TEST(AreaLight, PdfIntegratesToOneOverTheSphere) {
  // Seen from a point off-axis, so that the light is foreshortened.
  const AreaLight light(overhead_light(30.0, 20.0, 40.0));
  const Eigen::Vector3f from(10.0f, -5.0f, 0.0f);
  Rng rng(7);
  const int n = 400000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += light.pdf(from, uniform_sphere(rng));
  const double integral = 4 * std::numbers::pi * sum / n;
  EXPECT_NEAR(integral, 1.0, 0.03);
}

TEST(AreaLight, SamplesLieOnTheLightWithTheMatchingPdf) {
  const AreaLight light(overhead_light(30.0, 20.0, 40.0));
  const Eigen::Vector3f from(3.0f, 2.0f, 1.0f);
  Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector2f u(rng.uniform(), rng.uniform());
    const LightSample s = light.sample(from, u);
    const Eigen::Vector3f point = from + s.distance * s.direction;
    EXPECT_NEAR(point.z(), 40.0f, 1e-3f);
    EXPECT_LE(std::abs(point.x()), 15.0f + 1e-3f);
    EXPECT_LE(std::abs(point.y()), 10.0f + 1e-3f);
    EXPECT_NEAR(s.pdf, light.pdf(from, s.direction), 1e-4f * s.pdf);
  }
  EXPECT_FLOAT_EQ(light.area(), 600.0f);
  EXPECT_FLOAT_EQ(light.radiance().x(), 2.0f);
}

TEST(AreaLight, LightSamplingMatchesTheAnalyticIrradiance) {
  // E = L * pi * F for a Lambertian receiver under a parallel rectangle.
  const double a = 15.0, b = 10.0, h = 12.0;
  const AreaLight light(overhead_light(2 * a, 2 * b, h));
  const Eigen::Vector3f from = Eigen::Vector3f::Zero();
  Rng rng(11);
  const int n = 20000;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const LightSample s = light.sample(from, Eigen::Vector2f(rng.uniform(), rng.uniform()));
    sum += light.radiance().x() * s.direction.z() / s.pdf;
  }
  const double expected = 2.0 * std::numbers::pi * test::parallel_rectangle_form_factor(a, b, h);
  EXPECT_NEAR(sum / n, expected, 0.01 * expected);
}

TEST(AreaLight, IsOneSided) {
  const AreaLight light(overhead_light(10.0, 10.0, 10.0));
  EXPECT_TRUE(light.intersect({0, 0, 0}, {0, 0, 1}).has_value());
  EXPECT_FLOAT_EQ(*light.intersect({1, 1, 0}, {0, 0, 1}), 10.0f);
  EXPECT_FALSE(light.intersect({0, 0, 20}, {0, 0, -1}).has_value());  // behind it
  EXPECT_FALSE(light.intersect({20, 0, 0}, {0, 0, 1}).has_value());   // beside it
  EXPECT_EQ(light.sample({0, 0, 20}, {0.5f, 0.5f}).pdf, 0.0f);
}

TEST(AreaLight, RejectsBadLights) {
  AreaLightOptions light = overhead_light(10.0, 10.0, 10.0);
  light.width = 0.0;
  EXPECT_THROW(AreaLight{light}, Error);
  light = overhead_light(10.0, 10.0, 10.0);
  light.look_at = light.position;
  EXPECT_THROW(AreaLight{light}, Error);
  light = overhead_light(10.0, 10.0, 10.0);
  light.intensity = -1.0;
  EXPECT_THROW(AreaLight{light}, Error);
}

}  // namespace
}  // namespace lasyn
