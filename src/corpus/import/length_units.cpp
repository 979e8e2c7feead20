#include "corpus/import/length_units.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "face/marker_set.hpp"

namespace lasyn {
namespace {

// The RMS distance of some markers (column indices) from their centroid in one frame, or NaN
// where one is missing.
double spread(const Eigen::Ref<const Eigen::RowVectorXd>& frame, const std::vector<int>& columns) {
  Eigen::Matrix3Xd points(3, static_cast<Eigen::Index>(columns.size()));
  for (std::size_t k = 0; k < columns.size(); ++k)
    points.col(static_cast<Eigen::Index>(k)) = frame.segment<3>(3 * columns[k]).transpose();
  const Eigen::Vector3d centre = points.rowwise().mean();
  return std::sqrt((points.colwise() - centre).squaredNorm() / static_cast<double>(points.cols()));
}

}  // namespace

double centimetres_per_unit(std::string_view units, const std::string& where) {
  if (units == "mm") return 0.1;
  if (units == "cm") return 1;
  if (units == "m") return 100;
  if (units.empty()) throw Error(where, "the file does not say its units: give --units mm|cm|m");
  throw Error(where, fmt::format("units \"{}\" are not mm, cm or m: give --units", units));
}

void check_head_size(const Eigen::MatrixXd& template_markers, const std::vector<int>& present,
                     std::string_view units, const std::string& where) {
  // The skull's markers where there are enough of them, else all the template's there are.
  const Eigen::VectorXd weights = head_fit_weights(present);
  std::vector<int> columns;
  for (Eigen::Index i = 0; i < weights.size(); ++i)
    if (weights[i] > 0) columns.push_back(static_cast<int>(i));
  if (columns.size() < 2) return;
  std::vector<double> spreads;
  for (Eigen::Index f = 0; f < template_markers.rows(); ++f) {
    const double s = spread(template_markers.row(f), columns);
    if (std::isfinite(s)) spreads.push_back(s);
  }
  if (spreads.empty()) return;  // gap filling reports the missing markers
  std::nth_element(spreads.begin(), spreads.begin() + spreads.size() / 2, spreads.end());
  const Eigen::Matrix3Xd reference = template_positions(present);
  const double ratio =
      spreads[spreads.size() / 2] /
      spread(Eigen::Map<const Eigen::RowVectorXd>(reference.data(), reference.size()), columns);
  if (ratio >= 0.5 && ratio <= 2) return;
  throw Error(where, fmt::format("read in {} the skull markers spread {:.3g} times as far as a "
                                 "head's: give the file's units with --units mm|cm|m",
                                 units.empty() ? "cm" : units, ratio));
}

}  // namespace lasyn
