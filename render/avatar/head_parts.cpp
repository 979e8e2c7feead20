#include "render/avatar/head_parts.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "core/rng.hpp"

namespace lasyn {
namespace {

using V = Eigen::Vector3f;
constexpr float kPi = std::numbers::pi_v<float>;

// A closed surface of `rings` rings of `around` vertices between two poles; point(u, v) with u
// in [0, 1] from the first pole to the second and v in [0, 1) around.
void lathe(PartMesh& mesh, const std::vector<float>& us, int around,
           const std::function<V(float, float)>& point) {
  const int base = static_cast<int>(mesh.positions.size());
  mesh.positions.push_back(point(0, 0));
  for (float u : us) {
    for (int k = 0; k < around; ++k) mesh.positions.push_back(point(u, float(k) / around));
  }
  mesh.positions.push_back(point(1, 0));
  const int rings = static_cast<int>(us.size()), last = base + 1 + rings * around;
  auto at = [&](int r, int k) { return base + 1 + r * around + (k % around); };
  std::vector<Eigen::Vector3i> tris;
  for (int k = 0; k < around; ++k) {
    tris.emplace_back(base, at(0, k), at(0, k + 1));
    for (int r = 0; r + 1 < rings; ++r) {
      tris.emplace_back(at(r, k), at(r + 1, k), at(r + 1, k + 1));
      tris.emplace_back(at(r, k), at(r + 1, k + 1), at(r, k + 1));
    }
    tris.emplace_back(last, at(rings - 1, k + 1), at(rings - 1, k));
  }
  // The winding follows the parametrisation's handedness: make it face outwards.
  double volume = 0;
  const V c = mesh.positions[base];
  for (const auto& t : tris) {
    volume +=
        (mesh.positions[t[0]] - c).dot((mesh.positions[t[1]] - c).cross(mesh.positions[t[2]] - c));
  }
  for (auto t : tris) {
    if (volume < 0) std::swap(t[1], t[2]);
    mesh.triangles.push_back(t);
  }
}

std::vector<float> spaced(float from, float to, int count) {
  std::vector<float> u;
  for (int i = 1; i <= count; ++i) u.push_back(from + (to - from) * i / (count + 1));
  return u;
}

V mix(const V& a, const V& b, float t) { return a + t * (b - a); }

}  // namespace

PartMesh make_eyeball(const HeadParameters& p, int side, std::uint64_t seed) {
  PartMesh eye{{}, {}, {}, Material::Eye, side > 0 ? RigPart::EyeLeft : RigPart::EyeRight};
  const float r = static_cast<float>(p.eye_radius);
  const V centre = eye_centre(p, side);
  const float pupil = std::asin(static_cast<float>(p.pupil_radius) / r);
  const float iris = std::asin(static_cast<float>(p.iris_radius) / r);
  // Polar angles from the front pole, crowded at the pupil's and the iris's edges.
  std::vector<float> thetas = spaced(0, pupil - 0.01f, 3);
  for (float t : {pupil - 0.01f, pupil + 0.01f}) thetas.push_back(t);
  for (float t : spaced(pupil + 0.01f, iris - 0.015f, 6)) thetas.push_back(t);
  for (float t : {iris - 0.015f, iris + 0.015f}) thetas.push_back(t);
  for (float t : spaced(iris + 0.015f, kPi, 16)) thetas.push_back(t);
  std::vector<float> us;
  for (float t : thetas) us.push_back(t / kPi);
  Rng rng(seed ^ (side > 0 ? 0x6c656674ULL : 0x72696768ULL));
  const int around = 48;
  std::vector<float> streaks(around);
  for (float& s : streaks) s = static_cast<float>(rng.uniform(0.8, 1.2));
  const float brown = static_cast<float>(p.iris_brown);
  const V iris_colour = mix(V(0.16f, 0.22f, 0.30f), V(0.10f, 0.045f, 0.018f), brown);
  lathe(eye, us, around, [&](float u, float v) {
    const float theta = u * kPi, phi = 2 * kPi * v;
    // The cornea bulges over the iris.
    const float s = std::sin(theta) / std::sin(iris);
    const float bulge = theta < iris ? kCorneaBulge * (1 - s * s) : 0.0f;
    const float radius = r + bulge;
    const V dir(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    V colour;
    if (theta < pupil) {
      colour = V(0.01f, 0.01f, 0.01f);
    } else if (theta < iris) {
      // Darker at the limbus and the pupil's rim, lighter in between, streaked radially.
      const float t = (theta - pupil) / (iris - pupil);
      const float shade = (0.7f + 0.9f * t * (1 - t)) * (t > 0.85f ? 0.6f : 1.0f);
      colour = iris_colour * shade * streaks[static_cast<int>(v * around) % around];
    } else {
      // Sclera, faintly pinker towards the canthi and the back.
      const float back = std::clamp((theta - iris) / 1.2f, 0.0f, 1.0f);
      colour = mix(V(0.68f, 0.64f, 0.58f), V(0.62f, 0.46f, 0.42f), 0.4f * back);
    }
    eye.albedo.push_back(colour);
    return V(centre + radius * dir);
  });
  return eye;
}

namespace {

struct ToothShape {
  float width, height, depth;
};

// Central incisor to first molar.
constexpr ToothShape kTeeth[6] = {{0.85f, 1.0f, 0.65f}, {0.65f, 0.9f, 0.6f}, {0.75f, 1.0f, 0.75f},
                                  {0.7f, 0.8f, 0.85f},  {0.7f, 0.75f, 0.9f}, {1.0f, 0.7f, 1.0f}};

// Position and outward normal on the arch at arc length s from the midline (side +-1).
std::pair<V, V> arch_point(float s, int side, float front_z, float y) {
  float x = 0;
  const float step = 0.005f;
  for (float walked = 0; walked < s; x += step) {
    walked += step * std::sqrt(1 + std::pow(2 * 0.55f * x, 2.0f));
  }
  const V tangent = V(1, 0, -2 * 0.55f * x).normalized();
  const V outward(tangent.z() * -1.0f, 0, tangent.x());
  return {V(side * x, y, arch_z(x, front_z)), V(side * outward.x(), 0, outward.z())};
}

// Where a row stands: the labial face's depth at the midline and the incisal edge's height.
// The upper incisors reach 2 mm below the stomion, so that they show under the upper lip as
// soon as the lower lip drops; the lower ones stand behind them (the upper row's lingual face
// is 0.52 cm deep) and 2.5 mm higher (the overbite), so that the jaw's smaller drop still
// brings their edges into view behind the lower lip.
struct Row {
  float front_z, edge;
};
Row row_of(bool upper) {
  return upper ? Row{9.15f, lip_line_y(0) - 0.2f} : Row{8.55f, lip_line_y(0) + 0.05f};
}

// The tongue, cm: its centre below the lower incisal edge, its tip's gap behind the lower row's
// labial face (the incisors are 0.52 cm deep, the lateral ones stand further back on the
// arch), its half-length, its half-width (inside the arch's lingual faces: 1.4 meets the
// premolars) and how far its back rises (1.35 meets the back of the cavity).
constexpr float kTongueDepth = 0.6f, kTongueGap = 1.2f, kTongueLength = 1.7f,
                kTongueHalfWidth = 1.2f, kTongueRise = 1.15f;

PartMesh tooth_row(bool upper, Rng& rng) {
  PartMesh row{{}, {}, {}, Material::Teeth, upper ? RigPart::Skull : RigPart::Jaw};
  const auto [front_z, edge] = row_of(upper);
  for (int side : {1, -1}) {
    float s = 0;
    for (const ToothShape& shape : kTeeth) {
      const float scale = 0.72f * static_cast<float>(rng.uniform(0.97, 1.03));
      const float w = shape.width * scale, h = shape.height * (upper ? 1.0f : 0.9f);
      const float d = shape.depth * 0.8f;
      // Not a structured binding: clang 14 (the fuzz build's) cannot capture one in a lambda.
      const std::pair<V, V> point = arch_point(s + 0.5f * w, side, front_z, 0);
      const V root = point.first, outward = point.second;
      s += w;
      const V centre =
          root - 0.5f * d * outward + V(0, upper ? edge + 0.5f * h : edge - 0.5f * h, 0);
      const V along = V(0, 1, 0).cross(outward).normalized();
      const V colour = V(0.72f, 0.66f, 0.52f) * static_cast<float>(rng.uniform(0.92, 1.04));
      // A superellipsoid: boxy sides, rounded corners.
      lathe(row, spaced(0, 1, 10), 16, [&](float u, float v) {
        const float theta = u * kPi, phi = 2 * kPi * v;
        auto shaped = [](float c) { return std::copysign(std::pow(std::abs(c), 0.5f), c); };
        const float cy = shaped(std::cos(theta)), sx = shaped(std::sin(theta) * std::cos(phi));
        const float sz = shaped(std::sin(theta) * std::sin(phi));
        row.albedo.push_back(colour);
        return V(centre + 0.5f * h * cy * V::UnitY() + 0.5f * w * 0.96f * sx * along +
                 0.5f * d * sz * outward);
      });
    }
  }
  return row;
}

PartMesh gum(bool upper) {
  PartMesh g{{}, {}, {}, Material::Gums, upper ? RigPart::Skull : RigPart::Jaw};
  // Over the crowns' cervical third, as the gingival margin is.
  const Row r = row_of(upper);
  const float front_z = r.front_z - 0.3f;
  const float y = upper ? r.edge + 0.95f : r.edge - 0.85f;
  const float half = 2.05f;
  lathe(g, spaced(0, 1, 40), 14, [&](float u, float v) {
    const float x = (2 * u - 1) * half, phi = 2 * kPi * v;
    const float taper = std::pow(std::max(std::sin(kPi * u), 0.0f), 0.35f);
    const V tangent = V(1, 0, -2 * 0.55f * x).normalized();
    const V outward(-tangent.z(), 0, tangent.x());
    g.albedo.push_back(V(0.50f, 0.16f, 0.15f));
    return V(V(x, y, arch_z(x, front_z)) +
             taper * (0.32f * std::cos(phi) * V::UnitY() + 0.45f * std::sin(phi) * outward));
  });
  return g;
}

PartMesh tongue() {
  PartMesh t{{}, {}, {}, Material::Tongue, RigPart::Jaw};
  // On the mandible, so that it goes where the jaw carries it. The tip rests behind the lower
  // incisors' lingual face, below their edge, and the body bends up toward the back (by
  // kTongueRise ((1 - cos theta) / 2)^1.5 from the tip), as a tongue at rest rises to the
  // palate: the lower lip rides on the lower incisors as the jaw drops and hides most of
  // them, but the back of the tongue still shows above it.
  const Row lower = row_of(false);
  const V centre(0, lower.edge - kTongueDepth, lower.front_z - kTongueGap - kTongueLength);
  lathe(t, spaced(0, 1, 20), 32, [&](float u, float v) {
    const float theta = u * kPi, phi = 2 * kPi * v;
    // Pole at the tip; flatter on top, with a shallow median groove.
    V d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    if (d.y() > 0) d.y() *= 0.7f * (1 - 0.3f * std::exp(-d.x() * d.x() * 20));
    t.albedo.push_back(V(0.48f, 0.17f, 0.17f));
    const float rise = kTongueRise * std::pow(0.5f * (1 - d.z()), 1.5f);
    return V(centre + V(kTongueHalfWidth * d.x(), 0.6f * d.y() + rise, kTongueLength * d.z()));
  });
  return t;
}

}  // namespace

std::vector<PartMesh> make_mouth_parts(std::uint64_t seed) {
  Rng rng(seed ^ 0x74656574ULL);
  return {tooth_row(true, rng), tooth_row(false, rng), gum(true), gum(false), tongue()};
}

}  // namespace lasyn
