#include "corpus/import/head_frame_fit.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>

#include "core/error.hpp"
#include "face/face_bvh.hpp"
#include "face/marker_set.hpp"
#include "face/rigid_fit.hpp"

namespace lasyn {
namespace {

Eigen::Matrix3Xd row_points(const Eigen::MatrixXd& m, Eigen::Index frame) {
  const Eigen::VectorXd row = m.row(frame).transpose();
  return Eigen::Map<const Eigen::Matrix3Xd>(row.data(), 3, m.cols() / 3);
}

// The frames whose head-frame face is nearest the mean face.
std::vector<Eigen::Index> neutral_frames(const Eigen::MatrixXd& head_markers) {
  const Eigen::RowVectorXd mean = head_markers.colwise().mean();
  const Eigen::VectorXd distance = (head_markers.rowwise() - mean).rowwise().squaredNorm();
  std::vector<Eigen::Index> frames(static_cast<std::size_t>(head_markers.rows()));
  std::iota(frames.begin(), frames.end(), Eigen::Index{0});
  const auto keep = std::max<std::size_t>(
      1, static_cast<std::size_t>(kNeutralFraction * static_cast<double>(frames.size())));
  // Ties broken by frame number, so the choice does not depend on the sort's implementation.
  std::nth_element(frames.begin(), frames.begin() + static_cast<std::ptrdiff_t>(keep - 1),
                   frames.end(), [&](Eigen::Index a, Eigen::Index b) {
                     return distance[a] != distance[b] ? distance[a] < distance[b] : a < b;
                   });
  frames.resize(keep);
  return frames;
}

// Where markers rigid with the head sit in its frame: their mean there over `frames`.
Eigen::Matrix3Xd head_positions(const std::vector<HeadPose>& poses, const Eigen::MatrixXd& world,
                                const std::vector<Eigen::Index>& frames) {
  Eigen::Matrix3Xd sum = Eigen::Matrix3Xd::Zero(3, world.cols() / 3);
  for (Eigen::Index f : frames) {
    const HeadPose& pose = poses[static_cast<std::size_t>(f)];
    sum += pose.rotation().transpose() * (row_points(world, f).colwise() - pose.translation);
  }
  return sum / static_cast<double>(frames.size());
}

HeadPose fit_frame(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& observed,
                   const Eigen::VectorXd& weights, Eigen::Index frame, const std::string& file) {
  Eigen::Isometry3d fit;
  try {
    fit = fit_rigid(from, observed, weights);
  } catch (const Error&) {
    throw Error(file, fmt::format("frame {}: the stable and rigid markers are collinear, so the "
                                  "head rotation is not determined",
                                  frame));
  }
  HeadPose pose;
  pose.translation = fit.translation();
  pose.rotation_deg = zxy_euler_degrees(fit.linear());
  return pose;
}

std::vector<HeadPose> fit_poses(const Eigen::Matrix3Xd& from, const Eigen::MatrixXd& observed,
                                const Eigen::VectorXd& weights, const std::string& file) {
  std::vector<HeadPose> poses;
  for (Eigen::Index f = 0; f < observed.rows(); ++f)
    poses.push_back(fit_frame(from, row_points(observed, f), weights, f, file));
  return poses;
}

// Through the pose as stored, so that HeadPose::to_world gives the observed markers back.
Eigen::MatrixXd in_head_frame(const std::vector<HeadPose>& poses, const Eigen::MatrixXd& world) {
  Eigen::MatrixXd head(world.rows(), world.cols());
  for (Eigen::Index f = 0; f < world.rows(); ++f) {
    const HeadPose& pose = poses[static_cast<std::size_t>(f)];
    const Eigen::Matrix3Xd points =
        pose.rotation().transpose() * (row_points(world, f).colwise() - pose.translation);
    head.row(f) = Eigen::Map<const Eigen::RowVectorXd>(points.data(), points.size());
  }
  return head;
}

MarkerLayout layout_of(const WorldMarkers& world, const Eigen::Matrix3Xd& kept_rest) {
  std::vector<std::string> names;
  for (int t : world.template_indices) names.emplace_back(marker_set()[t].name);
  names.insert(names.end(), world.kept_names.begin(), world.kept_names.end());
  Eigen::Matrix3Xd rest(3, static_cast<Eigen::Index>(names.size()));
  rest << template_positions(world.template_indices), kept_rest;
  return marker_layout(std::move(names), rest);
}

// The second fit, of the template markers with the rig's rigid markers at their mean head-frame
// positions over the neutral frames of the first.
std::vector<HeadPose> refit_with_rigid(const WorldMarkers& world, const Eigen::Matrix3Xd& from,
                                       const Eigen::VectorXd& weights,
                                       const std::vector<HeadPose>& poses,
                                       const std::vector<Eigen::Index>& neutral,
                                       const std::string& file) {
  const Eigen::Matrix3Xd rigid = head_positions(poses, world.rigid, neutral);
  Eigen::Matrix3Xd both(3, from.cols() + rigid.cols());
  both << from, rigid;
  // The skull's own markers with the rig's, however few of the skull's the corpus has: the
  // face's markers only steady the first fit, when nothing else could.
  Eigen::VectorXd stable(from.cols());
  for (Eigen::Index i = 0; i < stable.size(); ++i)
    stable[i] = marker_set()[world.template_indices[static_cast<std::size_t>(i)]].stable;
  Eigen::VectorXd both_weights(both.cols());
  both_weights << (stable.sum() + static_cast<double>(rigid.cols()) >= 3 ? stable : weights),
      Eigen::VectorXd::Ones(rigid.cols());
  Eigen::MatrixXd observed(world.rigid.rows(), world.template_markers.cols() + world.rigid.cols());
  observed << world.template_markers, world.rigid;
  return fit_poses(both, observed, both_weights, file);
}

}  // namespace

FaceMotion fit_head_frame(const WorldMarkers& world, double frame_rate, const std::string& file) {
  const Eigen::Matrix3Xd from = template_positions(world.template_indices);
  const Eigen::VectorXd weights = head_fit_weights(world.template_indices);
  std::vector<HeadPose> poses = fit_poses(from, world.template_markers, weights, file);
  Eigen::MatrixXd template_head = in_head_frame(poses, world.template_markers);
  const std::vector<Eigen::Index> neutral = neutral_frames(template_head);
  if (world.rigid.cols() > 0) {
    poses = refit_with_rigid(world, from, weights, poses, neutral, file);
    template_head = in_head_frame(poses, world.template_markers);
  }
  FaceMotion motion;
  motion.frame_rate = frame_rate;
  motion.layout = layout_of(world, head_positions(poses, world.kept, neutral));
  motion.markers.resize(world.template_markers.rows(), motion.layout.coordinates());
  motion.markers << template_head, in_head_frame(poses, world.kept);
  motion.head = std::move(poses);
  return motion;
}

}  // namespace lasyn
