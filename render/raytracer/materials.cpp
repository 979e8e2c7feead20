#include "render/raytracer/materials.hpp"

#include <cmath>
#include <numbers>

namespace lasyn {
namespace {

constexpr float kSkinF0 = 0.028f;  // ((1.4 - 1) / (1.4 + 1))^2

std::array<MaterialModel, kMaterialCount> make_models() {
  std::array<MaterialModel, kMaterialCount> m{};
  auto& skin = m[static_cast<int>(Material::Skin)];
  skin = {{0.55f, 0.75f, 0.85f}, kSkinF0, 2, {0.35f, 0.7f}, {0.85f, 0.15f}};
  auto& lips = m[static_cast<int>(Material::Lips)];
  lips = {{0.6f, 0.8f, 0.85f}, kSkinF0, 2, {0.2f, 0.45f}, {0.7f, 0.3f}};
  m[static_cast<int>(Material::Hair)] = {{1.0f, 1.0f, 1.0f}, 0.046f, 1, {0.5f, 1.0f}, {1.0f, 0.0f}};
  m[static_cast<int>(Material::Eye)] = {{1.0f, 1.0f, 1.0f}, 0.025f, 1, {0.05f, 1.0f}, {1.0f, 0.0f}};
  m[static_cast<int>(Material::Teeth)] = {
      {0.9f, 0.95f, 1.0f}, 0.057f, 2, {0.15f, 0.4f}, {0.6f, 0.4f}};
  m[static_cast<int>(Material::Gums)] = {
      {0.6f, 0.8f, 0.85f}, 0.03f, 2, {0.1f, 0.35f}, {0.6f, 0.4f}};
  m[static_cast<int>(Material::Tongue)] = {
      {0.6f, 0.8f, 0.85f}, 0.03f, 2, {0.2f, 0.5f}, {0.5f, 0.5f}};
  m[static_cast<int>(Material::MouthCavity)] = {};
  m[static_cast<int>(Material::Cloth)] = {};
  return m;
}

}  // namespace

const MaterialModel& material_model(Material material) {
  static const std::array<MaterialModel, kMaterialCount> models = make_models();
  return models[static_cast<int>(material)];
}

Bsdf::Bsdf(Material material, const Eigen::Vector3f& albedo, const Eigen::Vector3f& shading_normal,
           const Eigen::Vector3f& wo)
    : model_(&material_model(material)), frame_(shading_normal), wo_local_(frame_.to_local(wo)) {
  coat_fresnel_ =
      has_specular() ? schlick_fresnel(model_->f0, std::max(0.0f, wo_local_.z())) : 0.0f;
  // The extra (1 - f0) leaves room for the coat's reflectance at rough half-vectors, which
  // exceeds F(o) a little: without it a white skin would reflect more than it receives.
  diffuse_scale_ = (1.0f - coat_fresnel_) * (1.0f - model_->f0) * albedo.array() *
                   (model_->diffuse_exponent + 1.0f) / (2.0f * std::numbers::pi_v<float>);
}

Eigen::Vector3f Bsdf::eval_diffuse(const Eigen::Vector3f& wi) const {
  const float cos_i = frame_.n.dot(wi);
  if (cos_i <= 0.0f) return Eigen::Vector3f::Zero();
  Eigen::Array3f falloff = Eigen::Array3f::Constant(cos_i);
  if (!(model_->diffuse_exponent == 1.0f).all()) falloff = falloff.pow(model_->diffuse_exponent);
  return (diffuse_scale_ * falloff).matrix();
}

float Bsdf::eval_specular(const Eigen::Vector3f& wi) const {
  const Eigen::Vector3f wi_local = frame_.to_local(wi);
  float value = 0.0f;
  for (int k = 0; k < model_->lobes; ++k) {
    value +=
        model_->weight[k] * GgxLobe{model_->alpha[k], model_->f0}.eval_cos(wo_local_, wi_local);
  }
  return value;
}

float Bsdf::specular_pdf(const Eigen::Vector3f& wi) const {
  const Eigen::Vector3f wi_local = frame_.to_local(wi);
  const float total = model_->weight[0] + model_->weight[1];
  float pdf = 0.0f;
  for (int k = 0; k < model_->lobes; ++k) {
    pdf +=
        model_->weight[k] / total * GgxLobe{model_->alpha[k], model_->f0}.pdf(wo_local_, wi_local);
  }
  return pdf;
}

Eigen::Vector3f Bsdf::sample_specular(const Eigen::Vector2f& u, float pick) const {
  const float total = model_->weight[0] + model_->weight[1];
  const int k = model_->lobes == 2 && pick * total >= model_->weight[0] ? 1 : 0;
  const GgxLobe lobe{model_->alpha[k], model_->f0};
  return frame_.to_world(lobe.sample(wo_local_, u));
}

Eigen::Vector3f Bsdf::ambient_reflectance() const {
  const Eigen::Array3f albedo =
      diffuse_scale_ * 2.0f * std::numbers::pi_v<float> / (model_->diffuse_exponent + 1.0f);
  return (albedo + coat_fresnel_).matrix();
}

}  // namespace lasyn
