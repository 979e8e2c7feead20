// The whole of `lasyn study analyse --ratings` (reading ratings.csv, screening, Figure 5's
// means, the correlations, per question the ANOVA, Tukey HSD and the crossed mixed model, and
// writing every table, the figure and report.html) on the paper's size, 1,245 rated videos
// (46 participants x 27, three questions each), and on 100,000 (3,704 participants), both over
// 760 videos, on every core. The ratings come from the paper-like rating model.
#include <fmt/format.h>

#include <cstdio>

#include "analysis/rating_model.hpp"
#include "core/csv_field.hpp"
#include "core/files.hpp"
#include "core/stopwatch.hpp"
#include "report/perception_analysis.hpp"
#include "tests/bench/bench_markdown.hpp"
#include "tests/support/scratch_dir.hpp"

namespace {

using namespace lasyn;

constexpr int kLaughs = 190, kPerParticipant = 27;

// Participant p rates videos p*27 .. p*27+26 (mod 760), which spreads the ratings evenly.
std::string ratings_csv(int participants) {
  const SyntheticRater rater(RatingModel{}, Rng(1));
  const auto questions = default_study_design().questions;
  std::string csv =
      csv_line({"participant", "video", "condition", "utterance", "question", "score"});
  for (int p = 0; p < participants; ++p)
    for (int i = 0; i < kPerParticipant; ++i) {
      const int video = (p * kPerParticipant + i) % (4 * kLaughs);
      const std::string condition = "C" + std::to_string(video % 4 + 1);
      const auto scores =
          rater.scores(std::uint64_t(p), std::uint64_t(video), rater.effect(condition), questions);
      for (std::size_t q = 0; q < questions.size(); ++q)
        csv += csv_line({std::to_string(p), std::to_string(video), condition,
                         "laugh_" + std::to_string(video / 4), questions[q].id,
                         std::to_string(scores[q])});
    }
  return csv;
}

double seconds_to_analyse(const testing_support::ScratchDir& dir, int participants) {
  const auto ratings = dir / fmt::format("ratings-{}.csv", participants);
  write_file(ratings, ratings_csv(participants));
  PerceptionAnalysisInput input;
  input.ratings = ratings;
  Stopwatch clock;
  analyse_perception_test(input, dir / fmt::format("analysis-{}", participants));
  return clock.seconds();
}

}  // namespace

int main() {
  const testing_support::ScratchDir dir("study_analysis_bench");
  bench::MarkdownTable table({"rated videos", "participants", "scores", "seconds"});
  for (const int participants : {46, 3704}) {
    const double seconds = seconds_to_analyse(dir, participants);
    const int rated = participants * kPerParticipant;
    std::printf("%d rated videos (%d participants): %.2f s\n", rated, participants, seconds);
    table.row({std::to_string(rated), std::to_string(participants), std::to_string(3 * rated),
               fmt::format("{:.2f}", seconds)});
  }
  bench::write_markdown_section(
      "## study_analysis_bench\n\nThe whole analysis (read, screen, means, correlations, ANOVA, "
      "Tukey HSD, the crossed mixed model per question, every file written), on all cores.\n\n" +
      table.str());
}
