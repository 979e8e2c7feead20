#pragma once

// The named numeric parameters of the procedural head, and the landmarks derived from them
// that several parts of the construction share (eye centres, the lip line, the dental arch).
//
// Units: lengths in cm in the head frame of marker_set.hpp (origin between the ears, x to the
// subject's left, y up, z forward); "scale" parameters are dimensionless factors of the
// default feature size; tones and mixes are in [0, 1].
#include <Eigen/Core>
#include <map>
#include <string>
#include <utility>

namespace lasyn {

struct HeadParameters {
  double grid_spacing;      // cm, marching-cubes cell size over the head (coarser below)
  double head_width;        // cm, cranial breadth above the ears
  double head_length;       // cm, glabella to the back of the head
  double crown_height;      // cm, top of the head above the ear line
  double jaw_width;         // cm, breadth across the angles of the mandible
  double chin_size;         // scale of the chin's prominence
  double nose_projection;   // cm, how far the tip stands ahead of the alar base
  double nose_tip_size;     // cm, radius of the nasal tip
  double lip_fullness;      // scale of the lips' thickness
  double mouth_gap;         // cm, gap between the lips at rest
  double brow_ridge;        // scale of the supraorbital ridge
  double cheekbone;         // scale of the zygomatic prominence
  double ear_length;        // cm
  double neck_radius;       // cm
  double shoulder_width;    // cm, acromion to acromion
  double eye_radius;        // cm, eyeball radius
  double iris_radius;       // cm
  double pupil_radius;      // cm
  double iris_brown;        // 0 blue-grey, 1 dark brown
  double skin_tone;         // 0 very light, 0.5 medium, 1 dark
  double skin_redness;      // how much cheeks, nose and ears redden
  double albedo_variation;  // scale of the seeded blotchiness
  double hair_darkness;     // 0 light brown, 1 near black
  double hair_thickness;    // cm, the hair cap's thickness over the scalp
  double hairline_height;   // cm, hairline above the ear line at the forehead's centre
  double brow_thickness;    // scale of the eyebrows' height
  double stubble;           // 0 clean-shaven, 1 a dark beard shadow
};

struct ParameterRange {
  double value, low, high;
};

// Every parameter by name with its default and allowed range.
const std::map<std::string, ParameterRange>& head_parameter_table();

// Defaults replaced by `overrides`; throws Error(source, "/avatar/parameters/NAME: ...") for an
// unknown name or a value out of range or not finite.
HeadParameters make_head_parameters(const std::map<std::string, double>& overrides,
                                    const std::string& source);

// Landmarks.
Eigen::Vector3f eye_centre(const HeadParameters& p, int side);  // side +1 left, -1 right
float lip_line_y(float x);
inline constexpr float kCorneaBulge = 0.06f;  // cm, the cornea's rise over the eyeball sphere
// The palpebral fissure: heights of the upper and lower lid margins above the eye centre at
// lateral offset `lateral` (cm, towards the outer canthus); they meet at |lateral| =
// eye_fissure_half_width.
std::pair<float, float> lid_margins(const HeadParameters& p, float lateral);
float eye_fissure_half_width(const HeadParameters& p);  // the stomion line's height at x, cm
inline constexpr float kMouthHalfWidth = 2.5f;          // the corners' |x|
// The dental arch: the incisal line's depth z at lateral offset x.
float arch_z(float x, float front_z);

}  // namespace lasyn
