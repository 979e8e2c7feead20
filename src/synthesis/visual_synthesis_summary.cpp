// What `lasyn synth` prints, and OUT/scores.csv.

#include <fmt/format.h>

#include "core/csv_field.hpp"
#include "synthesis/visual_synthesis.hpp"

namespace lasyn {
namespace {

std::string row(const char* name, const MotionError& e) {
  return fmt::format("    {:<20} {:>8.4f} {:>8.3f} {:>8.3f} {:>9.3f} {:>9.3f} {:>8.4f}\n", name,
                     e.marker_rmse_cm, e.head_translation_rmse_cm, e.head_rotation_rmse_deg,
                     e.head_movement_translation_rmse_cm, e.head_movement_rotation_rmse_deg,
                     e.largest_marker_jump_cm);
}

std::string csv_values(const ScoreTotals& t) {
  const MotionError e = t.finish();
  return fmt::format(",{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}", e.marker_rmse_cm,
                     e.head_translation_rmse_cm, e.head_rotation_rmse_deg,
                     e.head_movement_translation_rmse_cm, e.head_movement_rotation_rmse_deg,
                     e.largest_marker_jump_cm);
}

}  // namespace

std::string format_visual_synthesis_summary(const VisualSynthesisResult& r) {
  std::string out = fmt::format(
      "visual synthesis -> {}\n  {} utterances, {} frames ({:.1f} s of motion) written as BVH\n",
      r.out_dir.string(), r.utterances.size(), r.frames, double(r.frames) / 100);
  for (const SetScores& s : r.scores) {
    out += fmt::format(
        "  against the originals, {} ({} utterances, {} frames):\n"
        "    {:<20} {:>8} {:>8} {:>8} {:>9} {:>9} {:>8}\n",
        s.set, s.utterances, s.synthesized.frames, "", "markers", "head", "head", "movement",
        "movement", "largest");
    out += fmt::format("    {:<20} {:>8} {:>8} {:>8} {:>9} {:>9} {:>8}\n", "", "RMSE cm", "cm",
                       "deg", "cm", "deg", "jump cm");
    out += row("synthesized (HSMM)", s.synthesized.finish());
    out += row("neutral face", s.neutral.finish());
    out += row("class mean", s.class_mean.finish());
    out += fmt::format("    {:<20} {:>8} {:>8} {:>8} {:>9} {:>9} {:>8.4f}\n", "original", "", "",
                       "", "", "", s.original_jump_cm);
  }
  out += fmt::format("  time: {:.2f} s in all; generation {:.0f} frames per second of one thread\n",
                     r.seconds_total,
                     r.seconds_generating > 0 ? double(r.frames) / r.seconds_generating : 0);
  return out;
}

std::string visual_synthesis_scores_csv(const VisualSynthesisResult& r) {
  std::string out = "utterance,set,frames";
  for (const char* what : {"synth", "neutral", "class_mean"})
    for (const char* col :
         {"marker_rmse_cm", "translation_rmse_cm", "rotation_rmse_deg",
          "movement_translation_rmse_cm", "movement_rotation_rmse_deg", "largest_jump_cm"})
      out += std::string(",") + what + "_" + col;
  out += ",original_largest_jump_cm\n";
  for (const UtteranceSynthesis& u : r.utterances) {
    if (!u.synthesized) continue;
    out += fmt::format("{},{},{}", u.name, u.set, u.frames) + csv_values(*u.synthesized) +
           csv_values(*u.neutral) + csv_values(*u.class_mean) +
           fmt::format(",{:.6f}\n", u.original_jump_cm);
  }
  return out;
}

std::string visual_synthesis_marker_scores_csv(const VisualSynthesisResult& r) {
  std::string out = "set,marker,synth_rmse_cm,neutral_rmse_cm,class_mean_rmse_cm\n";
  for (const SetScores& s : r.scores) {
    const Eigen::VectorXd synth = s.synthesized.marker_rmse_cm();
    const Eigen::VectorXd neutral = s.neutral.marker_rmse_cm();
    const Eigen::VectorXd class_mean = s.class_mean.marker_rmse_cm();
    for (std::size_t m = 0; m < r.markers.size(); ++m) {
      const auto i = static_cast<Eigen::Index>(m);
      out += fmt::format("{},{},{:.6f},{:.6f},{:.6f}\n", s.set, csv_field(r.markers[m]), synth[i],
                         neutral[i], class_mean[i]);
    }
  }
  return out;
}

}  // namespace lasyn
