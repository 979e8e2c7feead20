#pragma once

#include <Eigen/Core>
#include <array>

#include "render/avatar/avatar_mesh.hpp"
#include "render/raytracer/local_frame.hpp"
#include "render/raytracer/microfacet.hpp"

namespace lasyn {

// The reflectance model of each Material: a diffuse base under up to two GGX specular lobes.
//
// Diffuse: f cos(i) = (1 - F(o)) (1 - f0) rho (a + 1) / (2 pi) cos(i)^a per colour channel, with
// rho the surface albedo and F(o) the Schlick reflectance of the coat at the view angle: what
// the coat does not reflect (with a margin, so that coat plus base never exceed 1). a = 1 is
// Lambert; a < 1 approximates subsurface scattering cheaply: light that enters where the surface
// faces the light leaks round toward grazing angles, so the shadow terminator softens, and more
// so in red, which scatters furthest in skin (a_red < a_green < a_blue). The (a + 1) / 2 factor
// keeps the hemispherical reflectance rho (1 - F(o)) for any a.
//
// Specular: weight_k GGX(alpha_k, f0) per lobe, the weights summing to at most 1. Skin uses two
// lobes (a tight sheen and a broad one, Schlick f0 = 0.028 for n = 1.4); lips a glossier pair;
// the eye's cornea a sharp lobe (alpha 0.05) that shows the lights' highlights over the sclera,
// iris and pupil given by the vertex albedo; teeth a glossy enamel lobe; gums and tongue wet
// lobes; hair one rough lobe; cloth and the mouth cavity are matte.
struct MaterialModel {
  Eigen::Array3f diffuse_exponent{1.0f, 1.0f, 1.0f};  // a per RGB channel, in (0, 1]
  float f0 = 0.0f;                                    // Schlick normal-incidence reflectance
  int lobes = 0;                                      // 0, 1 or 2
  std::array<float, 2> alpha{1.0f, 1.0f};             // GGX roughness per lobe
  std::array<float, 2> weight{0.0f, 0.0f};            // share of each lobe
};
const MaterialModel& material_model(Material material);

// A material evaluated at one shading point for one outgoing direction, all directions in
// world space and unit length. Reflectance values are f * cos(i), so that direct lighting is
// radiance * eval / pdf. Only the specular part is sampled (and combined with light sampling
// by multiple importance sampling); the diffuse part is lit by light sampling alone.
class Bsdf {
 public:
  Bsdf(Material material, const Eigen::Vector3f& albedo, const Eigen::Vector3f& shading_normal,
       const Eigen::Vector3f& wo);

  Eigen::Vector3f eval_diffuse(const Eigen::Vector3f& wi) const;
  float eval_specular(const Eigen::Vector3f& wi) const;  // colourless: the coat is dielectric
  float specular_pdf(const Eigen::Vector3f& wi) const;   // solid angle
  bool has_specular() const { return model_->lobes > 0; }
  // A direction from the specular lobes (u picks the direction, `pick` in [0, 1) the lobe).
  Eigen::Vector3f sample_specular(const Eigen::Vector2f& u, float pick) const;
  // The hemispherical reflectance under uniform incident light, approximated as the diffuse
  // albedo plus the coat's Fresnel reflectance at the view angle: what the environment term
  // scales by.
  Eigen::Vector3f ambient_reflectance() const;

 private:
  const MaterialModel* model_;
  LocalFrame frame_;
  Eigen::Vector3f wo_local_;
  Eigen::Array3f diffuse_scale_;  // (1 - F(o)) (1 - f0) rho (a + 1) / (2 pi)
  float coat_fresnel_;            // F(o)
};

}  // namespace lasyn
