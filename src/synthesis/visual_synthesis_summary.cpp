// What `lasyn synth` prints, and OUT/scores.csv.

#include <cstdio>

#include "synthesis/visual_synthesis.hpp"

namespace lasyn {
namespace {

std::string row(const char* name, const MotionError& e) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, "    %-20s %8.4f %8.3f %8.3f %9.3f %9.3f %8.4f\n", name,
                e.marker_rmse_cm, e.head_translation_rmse_cm, e.head_rotation_rmse_deg,
                e.head_movement_translation_rmse_cm, e.head_movement_rotation_rmse_deg,
                e.largest_marker_jump_cm);
  return buffer;
}

std::string csv_values(const ScoreTotals& t) {
  const MotionError e = t.finish();
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, ",%.6f,%.6f,%.6f,%.6f,%.6f,%.6f", e.marker_rmse_cm,
                e.head_translation_rmse_cm, e.head_rotation_rmse_deg,
                e.head_movement_translation_rmse_cm, e.head_movement_rotation_rmse_deg,
                e.largest_marker_jump_cm);
  return buffer;
}

}  // namespace

std::string format_visual_synthesis_summary(const VisualSynthesisResult& r) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer,
                "visual synthesis -> %s\n  %zu utterances, %zu frames (%.1f s of motion) written "
                "as BVH\n",
                r.out_dir.string().c_str(), r.utterances.size(), r.frames, double(r.frames) / 100);
  std::string out = buffer;
  for (const SetScores& s : r.scores) {
    std::snprintf(buffer, sizeof buffer,
                  "  against the originals, %s (%zu utterances, %zu frames):\n"
                  "    %-20s %8s %8s %8s %9s %9s %8s\n",
                  s.set.c_str(), s.utterances, s.synthesized.frames, "", "markers", "head", "head",
                  "movement", "movement", "largest");
    out += buffer;
    std::snprintf(buffer, sizeof buffer, "    %-20s %8s %8s %8s %9s %9s %8s\n", "", "RMSE cm", "cm",
                  "deg", "cm", "deg", "jump cm");
    out += buffer;
    out += row("synthesized (HSMM)", s.synthesized.finish());
    out += row("neutral face", s.neutral.finish());
    out += row("class mean", s.class_mean.finish());
    std::snprintf(buffer, sizeof buffer, "    %-20s %8s %8s %8s %9s %9s %8.4f\n", "original", "",
                  "", "", "", "", s.original_jump_cm);
    out += buffer;
  }
  std::snprintf(buffer, sizeof buffer,
                "  time: %.2f s in all; generation %.0f frames per second of one thread\n",
                r.seconds_total,
                r.seconds_generating > 0 ? double(r.frames) / r.seconds_generating : 0);
  out += buffer;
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
    char jump[64];
    std::snprintf(jump, sizeof jump, ",%.6f\n", u.original_jump_cm);
    out += u.name + "," + u.set + "," + std::to_string(u.frames) + csv_values(*u.synthesized) +
           csv_values(*u.neutral) + csv_values(*u.class_mean) + jump;
  }
  return out;
}

}  // namespace lasyn
