#include "render/avatar/head_parameters.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace lasyn {

const std::map<std::string, ParameterRange>& head_parameter_table() {
  static const std::map<std::string, ParameterRange> table{
      {"grid_spacing", {0.26, 0.15, 0.6}},    {"head_width", {15.0, 13.0, 17.0}},
      {"head_length", {19.6, 17.0, 22.0}},    {"crown_height", {13.0, 11.5, 14.5}},
      {"jaw_width", {11.8, 10.0, 13.5}},      {"chin_size", {1.0, 0.6, 1.4}},
      {"nose_projection", {2.1, 1.4, 3.0}},   {"nose_tip_size", {0.8, 0.6, 1.1}},
      {"lip_fullness", {1.0, 0.6, 1.4}},      {"mouth_gap", {0.16, 0.08, 0.6}},
      {"brow_ridge", {1.0, 0.5, 1.5}},        {"cheekbone", {1.0, 0.5, 1.5}},
      {"ear_length", {6.3, 5.0, 7.5}},        {"neck_radius", {6.0, 5.0, 7.0}},
      {"shoulder_width", {42.0, 34.0, 50.0}}, {"eye_radius", {1.2, 1.05, 1.3}},
      {"iris_radius", {0.6, 0.5, 0.7}},       {"pupil_radius", {0.2, 0.1, 0.35}},
      {"iris_brown", {0.75, 0.0, 1.0}},       {"skin_tone", {0.3, 0.0, 1.0}},
      {"skin_redness", {0.5, 0.0, 1.0}},      {"albedo_variation", {1.0, 0.0, 2.0}},
      {"hair_darkness", {0.8, 0.0, 1.0}},     {"hair_thickness", {0.8, 0.1, 1.5}},
      {"hairline_height", {11.0, 9.8, 13.0}}, {"brow_thickness", {1.0, 0.5, 1.5}},
      {"stubble", {0.35, 0.0, 1.0}},
  };
  return table;
}

HeadParameters make_head_parameters(const std::map<std::string, double>& overrides,
                                    const std::string& source) {
  const auto& table = head_parameter_table();
  std::map<std::string, double> values;
  for (const auto& [name, range] : table) values[name] = range.value;
  for (const auto& [name, value] : overrides) {
    const auto it = table.find(name);
    const std::string place = "/avatar/parameters/" + name;
    if (it == table.end()) throw Error(source, place + ": unknown procedural head parameter");
    if (!std::isfinite(value) || value < it->second.low || value > it->second.high) {
      throw Error(source, fmt::format("{}: {} is outside [{}, {}]", place, value, it->second.low,
                                      it->second.high));
    }
    values[name] = value;
  }
  return HeadParameters{
      values["grid_spacing"],     values["head_width"],     values["head_length"],
      values["crown_height"],     values["jaw_width"],      values["chin_size"],
      values["nose_projection"],  values["nose_tip_size"],  values["lip_fullness"],
      values["mouth_gap"],        values["brow_ridge"],     values["cheekbone"],
      values["ear_length"],       values["neck_radius"],    values["shoulder_width"],
      values["eye_radius"],       values["iris_radius"],    values["pupil_radius"],
      values["iris_brown"],       values["skin_tone"],      values["skin_redness"],
      values["albedo_variation"], values["hair_darkness"],  values["hair_thickness"],
      values["hairline_height"],  values["brow_thickness"], values["stubble"],
  };
}

Eigen::Vector3f eye_centre(const HeadParameters& p, int side) {
  // Under the brow markers and above the under-eye ones; the cornea's apex ends level with the
  // under-eye skin, as in profile photographs.
  return {side * 3.25f, 3.05f, 9.25f - static_cast<float>(p.eye_radius)};
}

float lip_line_y(float x) {
  const float u = x / kMouthHalfWidth;
  return -5.55f - 0.08f * u * u;
}

float eye_fissure_half_width(const HeadParameters& p) {
  // A little past the eyeball's silhouette: the canthi lie beyond the globe's edge.
  return 1.08f * static_cast<float>(p.eye_radius);
}

std::pair<float, float> lid_margins(const HeadParameters& p, float lateral) {
  const float w = eye_fissure_half_width(p);
  const float t = std::min(std::abs(lateral) / w, 1.0f);
  // The lateral canthus sits a little higher than the medial one.
  const float tilt = 0.06f * std::clamp(lateral / w, -1.0f, 1.0f) + 0.05f;
  const float scale = static_cast<float>(p.eye_radius) / 1.2f;
  // The upper lid covers the top of the iris, as at rest; the lower one just meets its rim.
  return {0.44f * scale * std::pow(1 - t * t, 0.6f) + tilt,
          -0.48f * scale * std::pow(1 - t * t, 0.7f) + tilt};
}

float arch_z(float x, float front_z) { return front_z - 0.55f * x * x; }

}  // namespace lasyn
