#pragma once

// lasyn study power: how likely a study of a design is to find its conditions' differences,
// by simulation and without a database. Each replicate draws the participants' videos one
// after another as `lasyn study serve` would (the balanced rule counting the earlier draws),
// rates them with the rating model (rating_model.hpp), and tests each question's ratings as
// the analysis does (condition_tests.hpp): the paper's ANOVA + Tukey HSD and the mixed model's
// Tukey-adjusted contrasts. A replicate's study of n participants is the first n of its study
// of the largest count, so that the curves over n share their random draws (common random
// numbers) and are smoother than independent replicates would make them.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/rating_model.hpp"
#include "study/study_design.hpp"
#include "study/video_assignment.hpp"

namespace lasyn {

// The videos a participant's draw comes from: the stimuli of STIM/manifest.json that are
// neither the design's training nor its gold videos. Throws Error as `lasyn study init` would
// refuse the design.
std::vector<AssignableVideo> power_pool(const std::filesystem::path& stimuli,
                                        const StudyDesign& design);

// For planning before any video exists: `laughs` laughs ("laugh_001", ...) x C1..C4, as the
// paper's 190 x 4 = 760. The design may name no training or gold video (Error otherwise).
std::vector<AssignableVideo> planned_pool(int laughs, const StudyDesign& design);

// "46", "10,20,46" or FROM:TO:STEP ("10:100:10"): ascending distinct counts of at least one
// participant. Throws Error beginning "--participants" otherwise.
std::vector<int> parse_participant_counts(std::string_view text);

struct PowerOptions {
  StudyDesign design = default_study_design();
  std::vector<AssignableVideo> videos;  // power_pool's
  std::vector<int> participants;        // parse_participant_counts'
  RatingModel model;
  int replicates = 1000;
  double confidence = 0.99;  // of every test, family-wise over a question's pairs
  std::uint64_t seed = 1;
};

// How often one outcome came out significant: a pair of conditions ("C1-C2"), every pair
// ("all") or at least one ("any"), for one question, analysis and participant count.
struct PowerCount {
  int participants = 0;
  std::string analysis;  // "tukey_hsd" (the paper's) or "mixed_model"
  std::string question, pair;
  int significant = 0, replicates = 0;
};

struct PowerResult {
  double confidence = 0;
  std::vector<PowerCount> counts;  // by participants, question, analysis, then pair
  // Mixed-model fits: all, those that failed (the replicate's mixed model found nothing) and
  // those whose optimiser stopped short of convergence.
  int mixed_fits = 0, unfitted = 0, unconverged = 0;
};

// Runs the replicates in parallel (core/parallel.hpp); the result is the same whatever the
// thread count. Throws Error for a bad option (naming it), or when a condition gets no
// ratings at a participant count.
PowerResult run_power_analysis(const PowerOptions& options);

// power.csv: a row per PowerCount with its power and Wilson's 95 % interval.
std::string power_csv(const PowerResult& result);
// The power curve: P(all pairs significant) against participants, a line per analysis for the
// first question and the other questions' points in its colour.
std::string power_svg(const PowerResult& result);
// The "all" powers, a line per participant count.
std::string format_power_summary(const PowerResult& result);

}  // namespace lasyn
