#pragma once

#include <Eigen/Core>

namespace lasyn {

// The GGX (Trowbridge-Reitz) isotropic microfacet model in a local frame whose z is the
// macro-surface normal; alpha is the roughness parameter (alpha = 0.05 is a sharp cornea
// highlight, 0.5 rough hair).
//   D(h)  = alpha^2 / (pi ((h.z)^2 (alpha^2 - 1) + 1)^2)
//   G1(v) = 2 v.z / (v.z + sqrt(alpha^2 + (1 - alpha^2) (v.z)^2))   (Smith, separable G2)
//   f(o, i) = F(o.h) D(h) G1(o) G1(i) / (4 o.z i.z),  h = normalize(o + i)
// Sampling draws visible normals (Heitz 2018): h with density G1(o) max(0, o.h) D(h) / o.z,
// which gives the reflected direction i = 2 (o.h) h - o the density G1(o) D(h) / (4 o.z).

float ggx_distribution(float cos_h, float alpha);
float ggx_smith_g1(float cos_v, float alpha);
// A visible normal for the outgoing direction `wo` (wo.z > 0), from u in [0, 1)^2.
Eigen::Vector3f sample_ggx_visible_normal(const Eigen::Vector3f& wo, float alpha,
                                          const Eigen::Vector2f& u);
// Schlick's approximation F = f0 + (1 - f0) (1 - cos)^5.
float schlick_fresnel(float f0, float cos_theta);

// One GGX lobe's reflectance f * cos(i) (Fresnel included) and its sampling density over the
// reflected direction's solid angle; both 0 unless wo and wi are above the surface.
struct GgxLobe {
  float alpha;
  float f0;
  float eval_cos(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const;
  float pdf(const Eigen::Vector3f& wo, const Eigen::Vector3f& wi) const;
  // The reflected direction; it may point below the surface (then its value is 0).
  Eigen::Vector3f sample(const Eigen::Vector3f& wo, const Eigen::Vector2f& u) const;
};

}  // namespace lasyn
