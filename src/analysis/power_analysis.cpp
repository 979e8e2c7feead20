#include "analysis/power_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "analysis/condition_tests.hpp"
#include "core/csv_field.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/progress.hpp"
#include "core/svg_plot.hpp"
#include "formats/stimulus_manifest.hpp"
#include "statistics/pairwise_comparison.hpp"
#include "study/study_init.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;

constexpr const char* kAnalyses[] = {"tukey_hsd", "mixed_model"};
constexpr const char* kAnalysisLabels[] = {"ANOVA + Tukey HSD (the paper's)",
                                           "mixed model, Tukey-adjusted"};
constexpr const char* kColours[] = {"#1f77b4", "#d62728"};
constexpr int kMostCounts = 1000, kMostParticipants = 100000;

[[noreturn]] void refuse_counts(std::string_view text) {
  throw Error(
      fmt::format("--participants {}: expected N, a list N1,N2,... or FROM:TO:STEP "
                  "(e.g. 10:100:10) of 1 to {} participants",
                  text.substr(0, 40), kMostParticipants));
}

int count_of(std::string_view text, std::string_view whole) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || value < 1 ||
      value > kMostParticipants)
    refuse_counts(whole);
  return value;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  for (std::size_t from = 0; from <= text.size();) {
    const std::size_t at = std::min(text.find(separator, from), text.size());
    parts.push_back(text.substr(from, at - from));
    from = at + 1;
  }
  return parts;
}

void check_options(const PowerOptions& o) {
  if (o.replicates < 1)
    throw Error(fmt::format("--replicates {}: expected at least 1", o.replicates));
  if (!(o.confidence > 0 && o.confidence < 1))
    throw Error(
        fmt::format("--confidence {}: expected a level in (0, 1), e.g. 0.99", o.confidence));
  if (o.participants.empty()) refuse_counts("");
  check_rating_model(o.model);
  if (o.design.questions.empty()) throw Error("the design has no questions");
}

// What one replicate found: hit[((count * questions + question) * 2 + analysis) * slots +
// slot], slot being a pair, then "all", then "any".
struct ReplicateOutcome {
  std::vector<char> hit;
  int unfitted = 0, unconverged = 0;
};

struct PrefixTests {
  std::vector<PairComparison> tukey, mixed;  // mixed: none when the model could not be fitted
  bool fitted = false, converged = false;
};

// The simulated study of a replicate: its rows, participant after participant, the scores of
// every question per row.
struct SimulatedRatings {
  std::vector<std::vector<double>> score;  // [question][row]
  std::vector<int> condition, participant, video;
  std::vector<std::size_t> rows_after;  // rows of the first p + 1 participants
};

class PowerSimulation {
 public:
  explicit PowerSimulation(const PowerOptions& options) : o_(options) {
    std::set<std::string> names;
    for (const AssignableVideo& v : o_.videos) names.insert(v.condition);
    conditions_.assign(names.begin(), names.end());
    if (conditions_.size() < 2)
      throw Error("the stimuli have fewer than two conditions: there is nothing to compare");
    check_effects_match(o_.model.effects, names, "the stimuli");
    const SyntheticRater check(o_.model, Rng(0));
    for (const AssignableVideo& v : o_.videos) {
      condition_of_.push_back(
          int(std::lower_bound(conditions_.begin(), conditions_.end(), v.condition) -
              conditions_.begin()));
      effect_of_.push_back(check.effect(v.condition));
    }
    for (std::size_t a = 0; a < conditions_.size(); ++a)
      for (std::size_t b = a + 1; b < conditions_.size(); ++b)
        pairs_.push_back(conditions_[a] + "-" + conditions_[b]);
  }

  std::size_t slots() const { return pairs_.size() + 2; }

  ReplicateOutcome replicate(std::size_t r) const {
    const Rng rng = Rng(o_.seed).fork(r);
    const SimulatedRatings ratings = simulate(rng);
    ReplicateOutcome outcome;
    const std::size_t questions = o_.design.questions.size();
    outcome.hit.assign(o_.participants.size() * questions * 2 * slots(), 0);
    for (std::size_t c = 0; c < o_.participants.size(); ++c) {
      for (std::size_t q = 0; q < questions; ++q) {
        const int n = o_.participants[c];
        const PrefixTests tests = test_prefix(ratings, q, n);
        outcome.unfitted += tests.fitted ? 0 : 1;
        outcome.unconverged += tests.fitted && !tests.converged ? 1 : 0;
        char* hit = &outcome.hit[(c * questions + q) * 2 * slots()];
        record(tests.tukey, hit);
        record(tests.mixed, hit + slots());
      }
    }
    return outcome;
  }

  PowerResult tally(const std::vector<ReplicateOutcome>& outcomes) const {
    PowerResult result;
    result.confidence = o_.confidence;
    const std::size_t questions = o_.design.questions.size();
    for (std::size_t c = 0; c < o_.participants.size(); ++c)
      for (std::size_t q = 0; q < questions; ++q)
        for (std::size_t a = 0; a < 2; ++a)
          for (std::size_t s = 0; s < slots(); ++s) {
            PowerCount count{o_.participants[c],
                             kAnalyses[a],
                             o_.design.questions[q].id,
                             s < pairs_.size()    ? pairs_[s]
                             : s == pairs_.size() ? "all"
                                                  : "any",
                             0,
                             o_.replicates};
            for (const ReplicateOutcome& outcome : outcomes)
              count.significant += outcome.hit[((c * questions + q) * 2 + a) * slots() + s];
            result.counts.push_back(count);
          }
    for (const ReplicateOutcome& outcome : outcomes) {
      result.unfitted += outcome.unfitted;
      result.unconverged += outcome.unconverged;
    }
    result.mixed_fits = int(outcomes.size() * o_.participants.size() * questions);
    return result;
  }

 private:
  // The largest count's participants, each drawing after the ones before as the server does.
  SimulatedRatings simulate(const Rng& rng) const {
    enum Stream : std::uint64_t { kDraws = 0, kRatings = 1 };
    const SyntheticRater rater(o_.model, rng.fork(kRatings));
    std::vector<AssignableVideo> pool = o_.videos;
    SimulatedRatings s;
    s.score.resize(o_.design.questions.size());
    for (int p = 0; p < o_.participants.back(); ++p) {
      Rng draw = rng.fork(kDraws).fork(std::uint64_t(p));
      for (const std::size_t v :
           draw_videos(pool, o_.design.videos_per_participant, o_.design.assignment, draw)) {
        ++pool[v].assignments;
        const std::vector<int> scores =
            rater.scores(std::uint64_t(p), v, effect_of_[v], o_.design.questions);
        for (std::size_t q = 0; q < scores.size(); ++q) s.score[q].push_back(scores[q]);
        s.condition.push_back(condition_of_[v]);
        s.participant.push_back(p);
        s.video.push_back(int(v));
      }
      s.rows_after.push_back(s.condition.size());
    }
    return s;
  }

  // Question q's ratings by the first n participants, the videos they rated numbered as items.
  QuestionRatings prefix(const SimulatedRatings& s, std::size_t q, int n) const {
    const std::size_t rows = s.rows_after[std::size_t(n) - 1];
    QuestionRatings ratings;
    ratings.score.assign(s.score[q].begin(), s.score[q].begin() + std::ptrdiff_t(rows));
    ratings.condition.assign(s.condition.begin(), s.condition.begin() + std::ptrdiff_t(rows));
    ratings.participant.assign(s.participant.begin(), s.participant.begin() + std::ptrdiff_t(rows));
    std::vector<int> item_of(o_.videos.size(), -1);
    for (std::size_t i = 0; i < rows; ++i) {
      int& item = item_of[std::size_t(s.video[i])];
      if (item < 0) item = ratings.items++;
      ratings.item.push_back(item);
    }
    ratings.conditions = int(conditions_.size());
    ratings.participants = n;
    return ratings;
  }

  // The mixed model cannot be fitted to every small simulated study (its random effects can
  // take up all of the variance): there it finds nothing, as a real analysis would report
  // nothing, and the paper's test stands alone.
  PrefixTests test_prefix(const SimulatedRatings& s, std::size_t q, int n) const {
    const QuestionRatings ratings = prefix(s, q, n);
    try {
      const ConditionTests tests = test_conditions(ratings, o_.confidence);
      return {tests.tukey, tests.mixed_pairs, true, tests.mixed.converged};
    } catch (const Error&) {
      std::vector<std::vector<double>> groups(conditions_.size());
      for (std::size_t i = 0; i < ratings.score.size(); ++i)
        groups[std::size_t(ratings.condition[i])].push_back(ratings.score[i]);
      try {
        return {tukey_hsd(groups, o_.confidence), {}, false, false};
      } catch (const Error& e) {
        throw Error(fmt::format("{} participants, {}: {}", n, o_.design.questions[q].id, e.what()));
      }
    }
  }

  void record(const std::vector<PairComparison>& pairs, char* hit) const {
    bool all = !pairs.empty(), any = false;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      hit[i] = pairs[i].significant;
      all = all && pairs[i].significant;
      any = any || pairs[i].significant;
    }
    hit[pairs_.size()] = all;
    hit[pairs_.size() + 1] = any;
  }

  const PowerOptions& o_;
  std::vector<std::string> conditions_, pairs_;
  std::vector<int> condition_of_;
  std::vector<double> effect_of_;
};

// Wilson's score interval at 95 %: within [0, 1], sensible at 0 and at n.
std::pair<double, double> wilson_interval(int k, int n) {
  constexpr double z = 1.959963984540054;
  const double p = double(k) / n, z2n = z * z / n;
  const double centre = (p + z2n / 2) / (1 + z2n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2n / (4 * n)) / (1 + z2n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

}  // namespace

std::vector<AssignableVideo> power_pool(const fs::path& stimuli, const StudyDesign& design) {
  const fs::path file = stimuli / "manifest.json";
  const StimulusManifest manifest = read_stimulus_manifest(file);
  std::vector<AssignableVideo> pool;
  try {
    pool = drawable_pool(manifest, design);
  } catch (const Error& e) {
    throw Error(file.string(), e.what());
  }
  if (pool.empty()) throw Error(file.string(), "has no videos to draw from");
  return pool;
}

std::vector<AssignableVideo> planned_pool(int laughs, const StudyDesign& design) {
  if (laughs < 1) throw Error("--laughs: needs at least one laugh");
  if (!design.training.empty() || !design.gold.empty())
    throw Error("--laughs: the design names training or gold videos, which only --stimuli has");
  std::vector<AssignableVideo> pool;
  for (int laugh = 1; laugh <= laughs; ++laugh)
    for (const char* condition : {"C1", "C2", "C3", "C4"})
      pool.push_back({condition, fmt::format("laugh_{:03}", laugh)});
  return pool;
}

std::vector<int> parse_participant_counts(std::string_view text) {
  std::vector<int> counts;
  const std::vector<std::string_view> range = split(text, ':');
  if (range.size() == 3) {
    const int from = count_of(range[0], text), to = count_of(range[1], text),
              step = count_of(range[2], text);
    if (to < from) refuse_counts(text);
    for (int n = from; n <= to && counts.size() <= kMostCounts; n += step) counts.push_back(n);
  } else if (range.size() == 1) {
    for (const std::string_view item : split(text, ',')) counts.push_back(count_of(item, text));
  } else {
    refuse_counts(text);
  }
  std::sort(counts.begin(), counts.end());
  counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
  if (counts.size() > kMostCounts)
    throw Error(
        fmt::format("--participants {}: more than {} counts", text.substr(0, 40), kMostCounts));
  return counts;
}

PowerResult run_power_analysis(const PowerOptions& options) {
  check_options(options);
  const PowerSimulation simulation(options);
  // A draw the design cannot make fails here, once, rather than in every replicate.
  Rng trial(options.seed);
  draw_videos(options.videos, options.design.videos_per_participant, options.design.assignment,
              trial);
  std::vector<ReplicateOutcome> outcomes(std::size_t(options.replicates));
  Progress progress("power: replicates", outcomes.size());
  parallel_for(outcomes.size(), [&](std::size_t r) {
    outcomes[r] = simulation.replicate(r);
    progress.advance();
  });
  return simulation.tally(outcomes);
}

std::string power_csv(const PowerResult& result) {
  std::string csv = csv_line({"participants", "analysis", "question", "pair", "significant",
                              "replicates", "power", "low95", "high95"});
  for (const PowerCount& c : result.counts) {
    const auto [low, high] = wilson_interval(c.significant, c.replicates);
    csv += csv_line({std::to_string(c.participants), c.analysis, c.question, c.pair,
                     std::to_string(c.significant), std::to_string(c.replicates),
                     fmt::format("{:.4f}", double(c.significant) / c.replicates),
                     fmt::format("{:.4f}", low), fmt::format("{:.4f}", high)});
  }
  return csv;
}

std::string power_svg(const PowerResult& result) {
  Plot plot;
  plot.title = fmt::format("Probability that every pair of conditions differs at {:g} %",
                           100 * result.confidence);
  plot.x_label = "participants";
  plot.y_label = "power";
  plot.y_min = 0;
  plot.y_max = 1;
  plot.legend_below = true;
  plot.integer_x_ticks = true;
  const std::string first = result.counts.empty() ? "" : result.counts.front().question;
  for (std::size_t a = 0; a < 2; ++a) {
    std::map<std::string, PlotSeries> by_question;
    for (const PowerCount& c : result.counts) {
      if (c.analysis != kAnalyses[a] || c.pair != "all") continue;
      PlotSeries& s = by_question[c.question];
      s.x.push_back(c.participants);
      s.y.push_back(double(c.significant) / c.replicates);
    }
    for (auto& [question, series] : by_question) {
      series.colour = kColours[a];
      if (question == first) {
        series.label = fmt::format("{} ({}{})", kAnalysisLabels[a], question,
                                   by_question.size() > 1 ? "; points: other questions" : "");
      } else {
        series.style = PlotSeries::Style::Points;
      }
      plot.series.push_back(series);
    }
  }
  return format_svg_plot(plot);
}

std::string format_power_summary(const PowerResult& result) {
  std::string text = fmt::format(
      "power, P(every pair significant at {:g} %) per question: Tukey HSD | mixed model\n",
      100 * result.confidence);
  std::map<int, std::string[2]> lines;
  for (const PowerCount& c : result.counts)
    if (c.pair == "all")
      lines[c.participants][c.analysis == kAnalyses[0] ? 0 : 1] +=
          fmt::format(" {} {:.3f}", c.question, double(c.significant) / c.replicates);
  for (const auto& [n, line] : lines)
    text += fmt::format("{:>6} participants:{} |{}\n", n, line[0], line[1]);
  if (result.unfitted || result.unconverged)
    text += fmt::format(
        "note: of {} mixed-model fits, {} failed (counted as finding nothing) and {} did not "
        "converge\n",
        result.mixed_fits, result.unfitted, result.unconverged);
  return text;
}

}  // namespace lasyn
