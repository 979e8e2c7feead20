// How fast fit_crossed_mixed_model fits perception-test ratings: the paper's test (46
// participants x 27 of 760 videos), a larger class (100 x 27), which the power simulation fits
// some 30,000 times, and 100,000 ratings (3,700 x 27), where the videos become the factor with
// fewer levels and so the dense part of each evaluation. Fits per second on one thread, the
// criterion's evaluations per fit, and the time of one analysis of three questions at 100,000.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>

#include "core/rng.hpp"
#include "core/stopwatch.hpp"
#include "statistics/crossed_mixed_model.hpp"
#include "tests/bench/bench_markdown.hpp"

namespace {

using namespace lasyn;

constexpr int kVideos = 760, kPerParticipant = 27;

// Integer scores 0..4 from condition means, participant and video effects and noise, each
// participant rating 27 distinct videos, a video's condition its index modulo 4.
CrossedMixedModelData ratings(int participants, Rng& rng) {
  const double means[4] = {2.6, 2.0, 2.3, 1.7};
  std::vector<double> u2(kVideos);
  for (double& u : u2) u = 0.5 * rng.normal();
  CrossedMixedModelData data;
  data.levels1 = participants;
  data.levels2 = kVideos;
  const int n = participants * kPerParticipant;
  data.x = Eigen::MatrixXd::Zero(n, 4);
  data.y.resize(n);
  std::vector<int> pool(kVideos);
  for (int p = 0, i = 0; p < participants; ++p) {
    const double u1 = 0.4 * rng.normal();
    for (int v = 0; v < kVideos; ++v) pool[v] = v;
    for (int k = 0; k < kPerParticipant; ++k, ++i) {
      std::swap(pool[k], pool[rng.integer(k, kVideos - 1)]);
      const int video = pool[k];
      data.level1.push_back(p);
      data.level2.push_back(video);
      data.x(i, video % 4) = 1;
      const double score = means[video % 4] + u1 + u2[video] + 0.8 * rng.normal();
      data.y[i] = std::clamp(std::round(score), 0.0, 4.0);
    }
  }
  return data;
}

struct Timing {
  double seconds_per_fit = 0, evaluations = 0;
};

// Fits data sets of one size, drawn beforehand, until a second has passed (at least 3 fits).
Timing time_fits(int participants, Rng& rng) {
  std::vector<CrossedMixedModelData> sets;
  for (int i = 0; i < 8; ++i) sets.push_back(ratings(participants, rng));
  Timing t;
  int fits = 0;
  const Stopwatch clock;
  while (fits < 3 || clock.seconds() < 1) {
    t.evaluations += fit_crossed_mixed_model(sets[fits % sets.size()]).evaluations;
    ++fits;
  }
  t.seconds_per_fit = clock.seconds() / fits;
  t.evaluations /= fits;
  return t;
}

}  // namespace

int main() {
  Rng rng(2014);
  bench::MarkdownTable table(
      {"ratings", "participants x videos", "ms per fit", "fits per second", "evaluations per fit"});
  for (const int participants : {46, 100, 3700}) {
    const Timing t = time_fits(participants, rng);
    const int rows = participants * kPerParticipant;
    std::printf(
        "%d ratings, %d participants x %d videos: %.3f ms per fit, %.1f fits/s, %.0f "
        "evaluations\n",
        rows, participants, kVideos, 1e3 * t.seconds_per_fit, 1 / t.seconds_per_fit, t.evaluations);
    table.row({fmt::format("{}", rows), fmt::format("{} x {}", participants, kVideos),
               fmt::format("{:.3f}", 1e3 * t.seconds_per_fit),
               fmt::format("{:.1f}", 1 / t.seconds_per_fit), fmt::format("{:.0f}", t.evaluations)});
  }
  // The analysis fits one model per question.
  const Stopwatch clock;
  for (int question = 0; question < 3; ++question) fit_crossed_mixed_model(ratings(3700, rng));
  const double analysis = clock.seconds();
  std::printf("three questions of 99,900 ratings: %.2f s\n", analysis);
  bench::write_markdown_section(
      "## crossed_mixed_model_bench: REML fits of two crossed random intercepts\n\n"
      "Integer scores 0..4, 4 conditions, each participant rating 27 of 760 videos; one "
      "thread.\n\n" +
      table.str() +
      fmt::format("\nThree questions of 99,900 ratings (3,700 participants), data drawn and "
                  "fitted: {:.2f} s.\n",
                  analysis));
}
