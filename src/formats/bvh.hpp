#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

// Biovision Hierarchy motion files: a joint hierarchy (HIERARCHY) and per-frame channel values
// (MOTION). Any hierarchy, one or more roots, any joint count, 0-6 distinct channels per joint
// in any order, End Sites.
enum class BvhChannel : std::uint8_t {
  Xposition,
  Yposition,
  Zposition,
  Xrotation,
  Yrotation,
  Zrotation
};

std::string_view channel_name(BvhChannel channel);

struct BvhJoint {
  std::string name;
  int parent = -1;  // index into Bvh::joints; -1 for a ROOT
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  std::vector<BvhChannel> channels;
  std::optional<Eigen::Vector3d> end_site;  // the OFFSET of this joint's End Site, if it has one
  std::size_t first_channel = 0;            // column of channels[0] within a motion frame
};

struct Bvh {
  std::vector<BvhJoint> joints;  // in file order: a parent always comes before its children
  double frame_time = 0.01;      // seconds per frame
  std::size_t frame_count = 0;
  std::vector<double> motion;  // frame_count rows of channel_count() values, row-major
  // Complete frame lines found after the frame_count declared by "Frames:". Exporters get the
  // count wrong by one (Boxing_Toes.bvh of Debian's assimp-testmodels); like assimp, the
  // parser checks such lines and ignores them, and says how many here so callers can tell.
  std::size_t surplus_frames = 0;

  std::size_t channel_count() const;
  std::span<const double> frame(std::size_t index) const;
  std::span<double> frame(std::size_t index);
  std::optional<int> find_joint(std::string_view name) const;
};

// Parses BVH text; `file` names the source in error messages ("FILE:LINE: ..."). Throws Error
// on any malformed input.
// Layout is free in HIERARCHY (tokens may spread over lines, braces may touch names, CRLF, tabs,
// blank lines); keywords are case-sensitive; joint names are one word and unique; every joint
// and End Site has one OFFSET; a joint has at most one CHANNELS (absent: none) and one End Site.
// "Frames: N" and "Frame Time: T" have their value on the keyword's line; then come exactly N
// non-blank lines of exactly channel_count() finite numbers each. Unlike assimp, which stops
// after N frames, lines beyond them are an error.
Bvh parse_bvh(std::string_view text, const std::string& file);
Bvh read_bvh(const std::filesystem::path& path);

// Text that parse_bvh reads back to an identical Bvh (shortest round-trip number formatting).
std::string format_bvh(const Bvh& bvh);
void write_bvh(const std::filesystem::path& path, const Bvh& bvh);  // atomically

}  // namespace lasyn
