#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

// Centimetres in one unit of a raw motion file's coordinates: "mm" 0.1, "cm" 1, "m" 100, as C3D's
// POINT:UNITS and TRC's Units spell them. Throws Error naming `where` for anything else (an
// empty C3D POINT:UNITS included: then --units must say).
double centimetres_per_unit(std::string_view units, const std::string& where);

// Units a file does not state (BVH) or states wrongly turn a head into a tenth or ten times its
// size, and the rest of the import would go on with it. `template_markers` (frames x 3 per
// marker of `present`, the template indices they are, cm as the units say, NaN for missing
// samples) must have skull markers (forehead, nose bridge; head_fit_weights) spread between half
// and twice the template's; otherwise Error naming `where`, the size found and `units`.
void check_head_size(const Eigen::MatrixXd& template_markers, const std::vector<int>& present,
                     std::string_view units, const std::string& where);

}  // namespace lasyn
