#include "render/avatar/head_surface.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/rng.hpp"
#include "render/avatar/smoothstep.hpp"

namespace lasyn {
namespace {

using V = Eigen::Vector3f;

float gauss(const V& p, const V& c, float sigma) {
  return std::exp(-(p - c).squaredNorm() / (2 * sigma * sigma));
}

enum class Region { Skin, Lips, Cavity, Hair, Cloth };

struct Classifier {
  const HeadShapeField& field;
  const HeadParameters& p;

  // How far below the garment's neckline q is, cm.
  float below_neckline(const V& q) const {
    const float front = std::max(0.0f, std::cos(std::atan2(q.x(), q.z() + 1.0f)));
    return -17.5f - 2.5f * front * front - q.y();
  }

  Region region(const V& q) const {
    // Where the garment's colour is complete, as for the hair and the lips.
    if (below_neckline(q) > 0.5f) return Region::Cloth;
    if (field.cavity(q) < 0.12f || (field.slit(q) < 0.1f && q.z() < 9.6f)) return Region::Cavity;
    // Inside the red's full colour, so that the change of gloss does not draw the triangles.
    if (field.vermilion(q) < -0.1f || field.slit(q) < 0.1f) {
      return Region::Lips;
    }
    // Where the hair colour is complete, so that the shading change hides in dark albedo.
    if (field.above_hairline(q) > 0.35f) return Region::Hair;
    return Region::Skin;
  }

  RigPart part(const V& q, float head_weight) const {
    if (head_weight < 0.5f) return RigPart::Body;
    if (field.cavity(q) < 0.12f && q.z() < 8.8f) {
      return q.y() > lip_line_y(q.x()) ? RigPart::Skull : RigPart::Jaw;
    }
    if (field.above_hairline(q) > 0) return RigPart::Skull;
    // The face reaches up to the hairline: the forehead markers ride on its skin.
    const float ex = q.x() / 7.0f, ey = (q.y() + 2.0f) / 13.5f;
    if (ex * ex + ey * ey < 1 && q.z() > 3.5f) return RigPart::Face;
    if (q.y() < -7.5f && q.z() > 1.0f) return RigPart::Face;
    return RigPart::Skull;
  }

  // How much of the mandible's motion a Face vertex follows. The lower lip rides on the lower
  // incisors and the chin on the bone, so the jaw owns them, out to the lower lip's markers and
  // beyond them to the opening; the share fades towards the mouth corners (held up by
  // zygomaticus), across the stomion (the upper lip is the maxilla's), towards the jaw's angles
  // (their markers carry them) and down the throat.
  float jaw_share(const V& q, RigPart part) const {
    if (part != RigPart::Face) return 0;
    const float below = lip_line_y(q.x()) - q.y();
    const float reach = std::min(2.4f + 0.5f * std::max(below, 0.0f), 4.0f);
    return smoothstep(-0.03f, 0.03f, below) * smoothstep(reach, reach - 1.2f, std::abs(q.x())) *
           smoothstep(-12.0f, -10.0f, q.y());
  }
};

Material material_of(Region r) {
  switch (r) {
    case Region::Skin: return Material::Skin;
    case Region::Lips: return Material::Lips;
    case Region::Cavity: return Material::MouthCavity;
    case Region::Hair: return Material::Hair;
    case Region::Cloth: return Material::Cloth;
  }
  return Material::Skin;
}

// Low-frequency blotchiness: a sum of seeded plane waves, about +-1.
class Blotches {
 public:
  explicit Blotches(Rng rng) {
    for (Wave& w : waves_) {
      V dir(static_cast<float>(rng.normal()), static_cast<float>(rng.normal()),
            static_cast<float>(rng.normal()));
      const float wavelength = static_cast<float>(rng.uniform(2.0, 7.0));
      w.k = dir.normalized() * (6.2831853f / wavelength);
      w.phase = static_cast<float>(rng.uniform(0, 6.2831853));
    }
  }
  float operator()(const V& q) const {
    float sum = 0;
    for (const Wave& w : waves_) sum += std::sin(w.k.dot(q) + w.phase);
    return sum / std::sqrt(static_cast<float>(waves_.size()) / 2);
  }

 private:
  struct Wave {
    V k;
    float phase;
  };
  std::array<Wave, 12> waves_;
};

V skin_base(double tone) {
  const V light(0.70f, 0.43f, 0.32f), medium(0.50f, 0.26f, 0.16f), dark(0.16f, 0.075f, 0.04f);
  const float t = static_cast<float>(tone);
  return t < 0.5f ? V(light + 2 * t * (medium - light)) : V(medium + (2 * t - 1) * (dark - medium));
}

V hair_colour(double darkness) {
  const V light(0.15f, 0.085f, 0.045f), dark(0.018f, 0.014f, 0.012f);
  return light + static_cast<float>(darkness) * (dark - light);
}

struct Painter {
  const HeadShapeField& field;
  const Classifier& classify;
  const HeadParameters& p;
  Blotches tint, shade;

  V skin(const V& q) const {
    V c = skin_base(p.skin_tone);
    const float v = static_cast<float>(p.albedo_variation);
    c *= 1 + 0.06f * v * shade(q);
    c = c.cwiseProduct(V(1 + 0.03f * v * tint(q), 1 - 0.02f * v * tint(q), 1));
    const V m(std::abs(q.x()), q.y(), q.z());
    const float red = static_cast<float>(p.skin_redness) *
                      std::min(1.0f, gauss(m, V(4.0f, -0.6f, 8.3f), 1.5f) +
                                         0.8f * gauss(q, V(0, -0.9f, 12.3f), 1.0f) +
                                         0.7f * gauss(m, V(7.6f, 0.5f, -1.2f), 1.6f));
    c = c.cwiseProduct(V(1 + 0.1f * red, 1 - 0.2f * red, 1 - 0.15f * red));
    const V eye = eye_centre(p, 1);
    const float sockets = gauss(m, eye + V(0.2f, -0.7f, 1.0f), 0.7f) +
                          0.6f * gauss(m, eye + V(-1.2f, 0.3f, 0.8f), 0.6f);
    c *= 1 - 0.12f * std::min(sockets, 1.0f);
    c *= 1 + 0.06f * smoothstep(5.5f, 8.5f, q.y()) * smoothstep(3.0f, 6.0f, q.z());
    const float beard = smoothstep(-1.0f, -3.0f, q.y() + 0.25f * m.x()) *
                        smoothstep(-14.0f, -10.0f, q.y()) * smoothstep(-1.5f, 3.5f, q.z());
    const float stubble = 0.45f * static_cast<float>(p.stubble) * beard;
    return c + stubble * (0.5f * hair_colour(p.hair_darkness) + V(0.01f, 0.012f, 0.016f) - c);
  }

  // Eyebrow density in [0, 1]: a band thicker at the head of the brow, tapering to its tail,
  // with soft edges so that the colour fades into the skin.
  float brow(const V& q) const {
    const float ax = std::abs(q.x());
    const float centre = 5.6f - 0.16f * (ax - 3.5f) * (ax - 3.5f);
    const float half = static_cast<float>(p.brow_thickness) * (0.42f - 0.045f * (ax - 1.0f));
    const float across = smoothstep(1.15f * half, 0.55f * half, std::abs(q.y() - centre));
    const float along = smoothstep(0.8f, 1.4f, ax) * smoothstep(5.9f, 5.2f, ax);
    return across * along * smoothstep(6.0f, 7.0f, q.z()) * (0.85f + 0.15f * shade(3.0f * q));
  }

  V hair(const V& q) const { return hair_colour(p.hair_darkness) * (1 + 0.15f * shade(q)); }

  // Smooth per-vertex colour: each border (vermilion, brows, hairline, neckline) is a blend
  // over a few millimetres, so it does not follow the triangle edges.
  V colour(Region r, const V& q) const {
    if (r == Region::Cavity) {
      // Wet mucosa, pink-red at the lips' inside and deeper red towards the throat.
      const float depth = smoothstep(9.5f, 5.0f, q.z());
      return V(0.50f, 0.17f, 0.16f) + depth * (V(0.34f, 0.07f, 0.07f) - V(0.50f, 0.17f, 0.16f));
    }
    const V base = skin(q);
    const float lips = std::max(smoothstep(0.08f, -0.08f, field.vermilion(q)),
                                smoothstep(0.2f, 0.05f, field.slit(q)));
    V c = base + lips * (base.cwiseProduct(V(0.84f, 0.58f, 0.74f)) - base);
    c += 0.8f * brow(q) * (hair(q) - c);
    const float scalp = smoothstep(-0.5f, 0.3f, field.above_hairline(q) + 0.12f * shade(2.0f * q));
    c += scalp * (hair(q) - c);
    const float cloth = smoothstep(-0.5f, 0.5f, classify.below_neckline(q));
    return c + cloth * (V(0.03f, 0.045f, 0.08f) * (1 + 0.1f * shade(q)) - c);
  }
};

}  // namespace

void paint_skin(AvatarMesh& mesh, const HeadShapeField& field, const HeadParameters& p,
                std::uint64_t seed) {
  const Classifier classify{field, p};
  const Rng rng(seed);
  const Painter paint{field, classify, p, Blotches(rng.fork(1)), Blotches(rng.fork(2))};
  const std::size_t n = mesh.positions.size();
  mesh.albedo.resize(n);
  mesh.parts.resize(n);
  mesh.head_weight.resize(n);
  mesh.jaw_share.resize(n);
  for (std::size_t v = 0; v < n; ++v) {
    const V& q = mesh.positions[v];
    mesh.head_weight[v] = smoothstep(-19.0f, -9.0f, q.y());
    mesh.parts[v] = classify.part(q, mesh.head_weight[v]);
    mesh.jaw_share[v] = classify.jaw_share(q, mesh.parts[v]);
    mesh.albedo[v] = paint.colour(classify.region(q), q).cwiseMax(0.0f).cwiseMin(1.0f);
  }
  mesh.materials.resize(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const V centroid =
        (mesh.positions[tri[0]] + mesh.positions[tri[1]] + mesh.positions[tri[2]]) / 3.0f;
    mesh.materials[t] = material_of(classify.region(centroid));
  }
}

}  // namespace lasyn
