#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

// work/visual/model.json: everything synthesis needs to turn generated visual parameters back
// into 99 marker coordinates and a head pose, and what the clustering found.
//
// Per frame the observation (visual/cmp) is [face PCA scores (k) | head pose (6)] with their
// deltas and delta-deltas, laid out stream by stream as HTS expects:
//   face: static k, delta k, delta-delta k;  head: static 6, delta 6, delta-delta 6.
// Markers in the head frame = neutral + pca_mean + basis * scores.
struct VisualModel {
  double frame_rate = 100;           // frames per second
  std::string units = "cm";          // marker coordinates and head translation
  std::vector<std::string> markers;  // the 99 dimensions are 3 per marker, x y z, this order
  Eigen::VectorXd neutral;           // 99: the neutral face, head frame
  Eigen::VectorXd pca_mean;          // 99: mean deformation (markers - neutral)
  Eigen::MatrixXd pca_basis;         // 99 x k: the kept components
  Eigen::VectorXd pca_eigenvalues;   // all 99, decreasing, cm^2
  Eigen::Matrix3d head_reference = Eigen::Matrix3d::Identity();  // head_pose_features.hpp
  // The GMM over the k PCA scores that segmented the frames, and the class of each component.
  Eigen::VectorXd gmm_weights;                   // components
  Eigen::MatrixXd gmm_means;                     // components x k
  std::vector<Eigen::MatrixXd> gmm_covariances;  // k x k each
  std::vector<std::string> gmm_classes;          // e.g. {"B", "N", "L"}
  double min_segment_seconds = 0;                // shortest segment kept in the transcriptions

  int components() const { return static_cast<int>(pca_basis.cols()); }
  int dimensions() const { return static_cast<int>(neutral.size()); }
  // Static values per frame: k + 6; the observation holds three times as many.
  int static_size() const { return components() + 6; }
};

inline constexpr std::string_view kVisualModelFormat = "lasyn-visual-model";
inline constexpr int kVisualModelVersion = 1;

// Throws Error naming the file and the offending field (a JSON pointer such as
// /pca/basis/3/1) for missing fields, wrong shapes, non-finite numbers, a head_reference that
// is not a rotation, or covariances that are not symmetric positive definite.
VisualModel parse_visual_model(std::string_view text, const std::string& file);
VisualModel read_visual_model(const std::filesystem::path& path);
// Numbers are written with 17 significant digits so that reading gives back the same doubles.
std::string format_visual_model(const VisualModel& model);
void write_visual_model(const std::filesystem::path& path, const VisualModel& model);  // atomic

}  // namespace lasyn
