// Any bytes given to parse_bvh either parse or throw lasyn::Error; whatever parses must format,
// re-parse to an identical Bvh, go through forward kinematics without trouble, and read as facial
// motion capture or throw lasyn::Error.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/error.hpp"
#include "face/face_bvh.hpp"
#include "formats/bvh.hpp"
#include "formats/bvh_kinematics.hpp"

namespace {

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same_vector(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}

bool same_joint(const lasyn::BvhJoint& a, const lasyn::BvhJoint& b) {
  return a.name == b.name && a.parent == b.parent && same_vector(a.offset, b.offset) &&
         a.channels == b.channels && a.end_site.has_value() == b.end_site.has_value() &&
         (!a.end_site || same_vector(*a.end_site, *b.end_site)) &&
         a.first_channel == b.first_channel;
}

bool identical(const lasyn::Bvh& a, const lasyn::Bvh& b) {
  return std::equal(a.joints.begin(), a.joints.end(), b.joints.begin(), b.joints.end(),
                    same_joint) &&
         same_bits(a.frame_time, b.frame_time) && a.frame_count == b.frame_count &&
         std::equal(a.motion.begin(), a.motion.end(), b.motion.begin(), b.motion.end(), same_bits);
}

// Kinematics on the first few frames only: the input may hold many.
void run_kinematics(const lasyn::Bvh& bvh) {
  const std::size_t frames = std::min<std::size_t>(bvh.frame_count, 3);
  for (std::size_t f = 0; f < frames; ++f) {
    lasyn::bvh_joint_positions(bvh, f);
    lasyn::bvh_end_site_positions(bvh, f);
  }
  lasyn::Bvh few = bvh;
  few.frame_count = frames;
  few.motion.resize(frames * bvh.channel_count());
  const Eigen::MatrixXd trajectories =
      lasyn::bvh_trajectories(few, lasyn::BvhPoints::joints_and_end_sites);
  if (trajectories.rows() != static_cast<Eigen::Index>(frames)) std::abort();
  // Both readings of a face BVH: the Head layout and world-space markers.
  try {
    const lasyn::FaceMotion motion = lasyn::face_motion_from_bvh(few, "fuzz.bvh");
    if (motion.frames() != frames) std::abort();
  } catch (const lasyn::Error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  lasyn::Bvh bvh;
  try {
    bvh = lasyn::parse_bvh(text, "fuzz.bvh");
  } catch (const lasyn::Error&) {
    return 0;
  }
  const std::string formatted = lasyn::format_bvh(bvh);
  const lasyn::Bvh again = lasyn::parse_bvh(formatted, "formatted.bvh");
  if (!identical(bvh, again) || lasyn::format_bvh(again) != formatted) std::abort();
  run_kinematics(bvh);
  return 0;
}
