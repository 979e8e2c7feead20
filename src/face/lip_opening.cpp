#include "face/lip_opening.hpp"

namespace lasyn {

std::vector<double> lip_opening(const FaceMotion& motion) {
  const std::optional<int> upper = motion.layout.find("UPPER_LIP_C");
  const std::optional<int> lower = motion.layout.find("LOWER_LIP_C");
  if (!upper || !lower) return {};
  std::vector<double> gap(motion.frames());
  for (std::size_t f = 0; f < gap.size(); ++f) {
    const auto row = motion.markers.row(static_cast<Eigen::Index>(f));
    gap[f] = (row.segment<3>(3 * *upper) - row.segment<3>(3 * *lower)).norm();
  }
  return gap;
}

}  // namespace lasyn
