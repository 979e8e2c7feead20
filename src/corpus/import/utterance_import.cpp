#include "corpus/import/utterance_import.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "corpus/import/gap_filling.hpp"
#include "corpus/import/head_frame_fit.hpp"
#include "corpus/import/length_units.hpp"
#include "corpus/import/marker_selection.hpp"
#include "corpus/import/motion_resampling.hpp"
#include "corpus/import/raw_motion_file.hpp"

namespace lasyn {
namespace {

// The carried markers' columns, in centimetres.
Eigen::MatrixXd carried_columns(const MarkerTrajectories& t, const std::vector<int>& carried,
                                double scale) {
  Eigen::MatrixXd out(t.frames(), 3 * static_cast<Eigen::Index>(carried.size()));
  for (std::size_t i = 0; i < carried.size(); ++i)
    out.middleCols(3 * static_cast<Eigen::Index>(i), 3) =
        scale * t.positions.middleCols(3 * carried[i], 3);
  return out;
}

std::vector<std::string> names_of(const MarkerTrajectories& t, const std::vector<int>& markers) {
  std::vector<std::string> names;
  for (int m : markers) names.push_back(t.names[static_cast<std::size_t>(m)]);
  return names;
}

void rotate_points(Eigen::MatrixXd& columns, const Eigen::Matrix3d& rotation) {
  for (Eigen::Index m = 0; m < columns.cols() / 3; ++m)
    columns.middleCols(3 * m, 3) = columns.middleCols(3 * m, 3) * rotation.transpose();
}

void report_gaps(UtteranceReport& r, const GapFilling& filling,
                 const std::vector<std::string>& names) {
  for (const FilledGap& g : filling.gaps) {
    ++r.gaps;
    r.gap_frames += g.frames;
    ++(g.method == GapFillMethod::Rigid ? r.rigid_fills : r.cubic_fills);
    if (g.long_gap)
      r.long_gaps.push_back({names[static_cast<std::size_t>(g.marker)], g.first, g.frames});
  }
}

double chosen_rate(const MarkerTrajectories& t, const MotionImportOptions& o,
                   const std::string& file) {
  const double rate = o.rate.value_or(t.rate_hz);
  if (!std::isfinite(rate) || rate <= 0)
    throw Error(file, fmt::format("frame rate {} Hz is not a positive number", rate));
  return rate;
}

}  // namespace

MotionImport import_motion(const std::filesystem::path& path, const MotionImportOptions& o) {
  const std::string file = path.string();
  const MarkerTrajectories raw = read_raw_motion(path);
  MotionImport result;
  UtteranceReport& r = result.report;
  r.motion_file = file;
  r.units = o.units.value_or(raw.units);
  r.centimetres_per_unit = centimetres_per_unit(r.units, file);
  r.source_rate = chosen_rate(raw, o, file);
  r.source_frames = raw.frames();

  const MarkerSelection selection = select_markers(raw.names, o.markers, file);
  r.rigid = names_of(raw, selection.rigid);
  r.kept = names_of(raw, selection.kept);
  r.dropped = selection.dropped;
  r.unmapped = selection.unmapped;

  std::vector<int> present, carried;
  for (int t = 0; t < static_cast<int>(selection.template_markers.size()); ++t) {
    if (selection.template_markers[static_cast<std::size_t>(t)] < 0) continue;
    present.push_back(t);
    carried.push_back(selection.template_markers[static_cast<std::size_t>(t)]);
  }
  const auto template_columns = 3 * static_cast<Eigen::Index>(present.size());
  const auto rigid_columns = 3 * static_cast<Eigen::Index>(selection.rigid.size());
  carried.insert(carried.end(), selection.rigid.begin(), selection.rigid.end());
  carried.insert(carried.end(), selection.kept.begin(), selection.kept.end());
  Eigen::MatrixXd columns = carried_columns(raw, carried, r.centimetres_per_unit);
  check_head_size(columns.leftCols(template_columns), present, r.units, file);
  const std::vector<std::string> names = names_of(raw, carried);
  const auto max_gap = static_cast<Eigen::Index>(std::floor(o.max_gap_seconds * r.source_rate));
  const GapFilling filling = fill_gaps(columns, names, max_gap, file);
  report_gaps(r, filling, names);

  const CaptureAxes axes =
      detect_capture_axes(columns.leftCols(template_columns), present, o.up, o.forward, file);
  r.up = axes.up.name();
  r.forward = axes.forward.name();
  r.up_detected = !o.up;
  r.forward_detected = !o.forward;
  rotate_points(columns, capture_to_world(axes));

  r.resampled = r.source_rate != o.motion_rate;
  std::vector<bool> flags = filling.flagged;
  if (r.resampled) {
    columns = resample_catmull_rom(columns, r.source_rate, o.motion_rate);
    flags = resample_frame_flags(flags, r.source_rate, o.motion_rate);
  }
  r.frames = columns.rows();
  r.flagged_frames = flagged_ranges(flags);

  WorldMarkers world;
  world.template_markers = columns.leftCols(template_columns);
  world.template_indices = present;
  world.rigid = columns.middleCols(template_columns, rigid_columns);
  world.kept = columns.rightCols(columns.cols() - template_columns - rigid_columns);
  world.kept_names = r.kept;
  result.motion = fit_head_frame(world, o.motion_rate, file);
  r.markers = result.motion.layout.names;
  r.motion_seconds = result.motion.duration();
  return result;
}

}  // namespace lasyn
