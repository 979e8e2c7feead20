#include "render/raytracer/materials.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "core/rng.hpp"
#include "render/raytracer/microfacet.hpp"

namespace lasyn {
namespace {

constexpr Material kAll[] = {Material::Skin,   Material::Lips,        Material::Hair,
                             Material::Eye,    Material::Teeth,       Material::Gums,
                             Material::Tongue, Material::MouthCavity, Material::Cloth};

Eigen::Vector3f view_at(double theta_deg) {
  const double t = theta_deg * std::numbers::pi / 180.0;
  return Eigen::Vector3d(std::sin(t), 0.0, std::cos(t)).cast<float>();
}

Eigen::Vector3f uniform_hemisphere(Rng& rng) {
  const double z = rng.uniform(), phi = rng.uniform(0.0, 2 * std::numbers::pi);
  const double r = std::sqrt(1 - z * z);
  return Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), z).cast<float>();
}

// The white-furnace albedo of a white material: the diffuse part, which depends on the
// incident direction through its cosine alone, by midpoint quadrature over the cosine; the
// specular part by its own importance sampling (whose consistency with the pdf is checked
// below), as uniform sampling cannot resolve the cornea's sharp lobe.
Eigen::Vector3d white_furnace_albedo(Material m, const Eigen::Vector3f& wo, int n) {
  const Bsdf bsdf(m, Eigen::Vector3f::Ones(), Eigen::Vector3f::UnitZ(), wo);
  Eigen::Vector3d diffuse = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const double mu = (i + 0.5) / n;
    const Eigen::Vector3f wi = Eigen::Vector3d(std::sqrt(1 - mu * mu), 0.0, mu).cast<float>();
    diffuse += bsdf.eval_diffuse(wi).cast<double>() * (2 * std::numbers::pi / n);
  }
  Rng rng(5);
  double specular = 0.0;
  for (int i = 0; bsdf.has_specular() && i < n; ++i) {
    const Eigen::Vector3f wi =
        bsdf.sample_specular(Eigen::Vector2f(rng.uniform(), rng.uniform()), rng.uniform());
    const float pdf = bsdf.specular_pdf(wi);
    if (pdf > 0.0f) specular += bsdf.eval_specular(wi) / pdf / n;
  }
  return diffuse.array() + specular;
}

TEST(Materials, WhiteFurnaceAlbedoAtMostOne) {
  for (Material m : kAll) {
    for (double theta : {0.0, 30.0, 60.0, 75.0, 88.0}) {
      const Eigen::Vector3d albedo = white_furnace_albedo(m, view_at(theta), 100000);
      EXPECT_LE(albedo.maxCoeff(), 1.0005) << material_name(m) << " at " << theta;
      // Away from grazing little is lost to the coat's single scattering.
      if (theta <= 60.0) {
        EXPECT_GE(albedo.minCoeff(), 0.85) << material_name(m) << " at " << theta;
      }
    }
  }
}

TEST(Materials, LambertHasTheExactAlbedo) {
  const Bsdf bsdf(Material::Cloth, Eigen::Vector3f(0.5f, 0.25f, 1.0f), Eigen::Vector3f::UnitZ(),
                  view_at(30.0));
  const Eigen::Vector3f wi = view_at(-60.0);
  const Eigen::Vector3f value = bsdf.eval_diffuse(wi);
  EXPECT_NEAR(value.x(), 0.5 * 0.5 / std::numbers::pi, 1e-6);  // rho cos / pi, cos = 0.5
  EXPECT_NEAR(value.z(), 1.0 * 0.5 / std::numbers::pi, 1e-6);
  EXPECT_EQ(bsdf.eval_specular(wi), 0.0f);
  EXPECT_FALSE(bsdf.has_specular());
  EXPECT_TRUE(bsdf.ambient_reflectance().isApprox(Eigen::Vector3f(0.5f, 0.25f, 1.0f)));
}

TEST(Materials, SkinSoftensTheTerminatorMostInRed) {
  const Bsdf skin(Material::Skin, Eigen::Vector3f::Ones(), Eigen::Vector3f::UnitZ(), view_at(0));
  const Eigen::Vector3f grazing = skin.eval_diffuse(view_at(80.0));
  const Eigen::Vector3f facing = skin.eval_diffuse(view_at(0.0));
  const Eigen::Vector3f ratio = grazing.cwiseQuotient(facing);
  EXPECT_GT(ratio.x(), ratio.y());
  EXPECT_GT(ratio.y(), std::cos(80.0 * std::numbers::pi / 180.0));  // softer than Lambert
  EXPECT_EQ(skin.eval_diffuse(view_at(95.0)).maxCoeff(), 0.0f);
}

// Importance sampling's estimate f cos / pdf must agree with uniform sampling, and the pdf
// must integrate to at most 1 over the hemisphere (VNDF samples may fall below it).
TEST(Materials, SpecularSamplingIsConsistentWithItsPdf) {
  for (Material m : kAll) {
    const Eigen::Vector3f wo = view_at(40.0);
    const Bsdf bsdf(m, Eigen::Vector3f::Ones(), Eigen::Vector3f::UnitZ(), wo);
    if (!bsdf.has_specular()) continue;
    Rng rng(9);
    const int n = 200000;
    double sampled = 0.0, uniform = 0.0, pdf_integral = 0.0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3f wi =
          bsdf.sample_specular(Eigen::Vector2f(rng.uniform(), rng.uniform()), rng.uniform());
      const float pdf = bsdf.specular_pdf(wi);
      if (wi.z() > 0.0f && pdf > 0.0f) sampled += bsdf.eval_specular(wi) / pdf;
      const Eigen::Vector3f wu = uniform_hemisphere(rng);
      uniform += bsdf.eval_specular(wu);
      pdf_integral += bsdf.specular_pdf(wu);
    }
    uniform *= 2 * std::numbers::pi / n;
    pdf_integral *= 2 * std::numbers::pi / n;
    EXPECT_NEAR(sampled / n, uniform, 0.05 * uniform + 1e-3) << material_name(m);
    // Sharp lobes (the cornea) are poorly integrated by uniform sampling: loose bound.
    EXPECT_LE(pdf_integral, m == Material::Eye ? 1.2 : 1.02) << material_name(m);
    EXPECT_GE(pdf_integral, 0.8) << material_name(m);
  }
}

TEST(Microfacet, GgxDistributionIsNormalisedOverProjectedArea) {
  // integral D(h) cos(h) dh over the hemisphere = 1.
  for (float alpha : {0.1f, 0.35f, 0.8f}) {
    Rng rng(1);
    const int n = 400000;
    double sum = 0.0;
    for (int i = 0; i < n; ++i) {
      // Cosine-weighted directions: the estimator is D cos / (cos / pi) = pi D.
      const double r = std::sqrt(rng.uniform());
      sum += std::numbers::pi * ggx_distribution(static_cast<float>(std::sqrt(1 - r * r)), alpha);
    }
    EXPECT_NEAR(sum / n, 1.0, alpha < 0.2f ? 0.05 : 0.01) << alpha;
  }
  EXPECT_NEAR(schlick_fresnel(0.028f, 1.0f), 0.028f, 1e-7f);
  EXPECT_NEAR(schlick_fresnel(0.028f, 0.0f), 1.0f, 1e-7f);
}

}  // namespace
}  // namespace lasyn
