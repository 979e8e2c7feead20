// `lasyn study analyse` on ratings shaped like the paper's study (30 participants, 27 videos
// each out of 160, four conditions, three questions), against scipy and statsmodels reading the
// same ratings.csv: Figure 5's means, SDs, SEs and both intervals, Pearson's r with its Fisher
// interval, the one-way ANOVA, Tukey HSD at 99 % (pairwise_tukeyhsd), and the crossed mixed
// model (MixedLM with variance components). Then the screening rules, and report.html in
// headless Chromium.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "core/csv_field.hpp"
#include "core/csv_table.hpp"
#include "core/files.hpp"
#include "core/rng.hpp"
#include "tests/support/command.hpp"
#include "tests/support/headless_chromium.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
namespace fs = std::filesystem;
using testing::HasSubstr;
using testing::Not;
using testing_support::chromium_command;
using testing_support::lasyn_command;
using testing_support::missing_programs;
using testing_support::missing_python_modules;
using testing_support::oracle_missing;
using testing_support::output_tail;
using testing_support::root_attribute;
using testing_support::run_checked;
using testing_support::run_command;
using testing_support::ScratchDir;
using testing_support::shell_quoted;

constexpr int kParticipants = 30, kLaughs = 40, kPerParticipant = 27;
// Approximately the paper's Figure 5: C1 > C3 > C2 > C4.
constexpr double kLevels[] = {2.9, 1.6, 2.4, 1.2};

double score(double latent) { return std::clamp(std::round(latent), 0.0, 4.0); }

// Participant 7 fails the trapping video; participant 11 gives 2 to everything.
void write_study_files(const fs::path& dir) {
  Rng rng(2026);
  std::vector<double> video_effect(4 * kLaughs);
  for (double& v : video_effect) v = rng.normal(0, 0.4);
  std::string ratings = csv_line({"participant", "video", "condition", "utterance", "kind",
                                  "question", "score", "seconds_to_rate", "ended"});
  std::string participants =
      csv_line({"participant", "status", "user_agent", "quality_failures", "pre_age", "pre_gender",
                "pre_audio_expert", "pre_listening"});
  for (int p = 1; p <= kParticipants; ++p) {
    Rng own = rng.fork(std::uint64_t(p));
    const double bias = own.normal(0, 0.5);
    std::vector<int> videos(4 * kLaughs);
    for (int v = 0; v < 4 * kLaughs; ++v) videos[v] = v;
    for (int i = 0; i < kPerParticipant; ++i)
      std::swap(videos[i], videos[own.integer(i, 4 * kLaughs - 1)]);
    for (int i = 0; i < kPerParticipant; ++i) {
      const int v = videos[i], c = v % 4;
      const double shared = kLevels[c] + bias + video_effect[v] + own.normal(0, 0.7);
      for (const char* q : {"Q1", "Q2", "Q3"}) {
        const double s = p == 11 ? 2 : score(shared + own.normal(0, 0.35));
        ratings += csv_line({std::to_string(p), "v" + std::to_string(v),
                             "C" + std::to_string(c + 1), "laugh_" + std::to_string(v / 4), "test",
                             q, fmt::format("{}", s), "3.5", "true"});
      }
    }
    for (const char* q : {"Q1", "Q2", "Q3"})
      ratings += csv_line({std::to_string(p), "trap", "C1", "laugh_0", "trapping", q,
                           p == 7 ? "0" : "3", "2", "true"});
    participants += csv_line({std::to_string(p), "finished", "Mozilla/5.0",
                              p == 7 ? "trapping" : (p == 11 ? "straightlining" : ""),
                              std::to_string(18 + p), p % 3 ? "male" : "female",
                              p % 5 ? "no" : "yes", p % 4 ? "headphones" : "loudspeakers"});
  }
  write_file(dir / "ratings.csv", ratings);
  write_file(dir / "participants.csv", participants);
}

// Reads the ratings and lasyn's tables, recomputes each with scipy and statsmodels, and prints
// a JSON object of the largest absolute differences (and the values they come from).
constexpr const char* kOracle = R"(
import itertools, json, sys
import numpy as np, pandas as pd
from scipy import stats
import statsmodels.api as sm
from statsmodels.stats.multicomp import pairwise_tukeyhsd

ratings_file, out = sys.argv[1], sys.argv[2]
r = pd.read_csv(ratings_file, dtype={'participant': str})
r = r[r.kind == 'test']
diff = {}
def worst(name, a, b):
    d = float(np.max(np.abs(np.asarray(a, float) - np.asarray(b, float))))
    diff[name] = max(diff.get(name, 0.0), d)

means = pd.read_csv(out + '/means.csv')
for _, m in means.iterrows():
    x = r[(r.question == m.question) & (r.condition == m.condition)].score.to_numpy()
    n = len(x); sd = x.std(ddof=1); se = sd / np.sqrt(n)
    lo, hi = stats.t.interval(0.95, n - 1, loc=x.mean(), scale=se)
    k = n * x.mean() / 4.0  # Clopper-Pearson on the scores mapped to [0, 1]
    blo = 0.0 if k == 0 else stats.beta.ppf(0.025, k, n - k + 1)
    bhi = 1.0 if k == n else stats.beta.ppf(0.975, k + 1, n - k)
    worst('n', m.n, n)
    worst('mean', m['mean'], x.mean()); worst('sd', m.sd, sd); worst('se', m.se, se)
    worst('t_interval', [m.t_low, m.t_high], [lo, hi])
    worst('bounded_interval', [m.bounded_low, m.bounded_high], [4 * blo, 4 * bhi])

wide = r.pivot_table(index=['participant', 'video'], columns='question', values='score')
for _, c in pd.read_csv(out + '/correlations.csv').iterrows():
    both = wide[[c.question_a, c.question_b]].dropna()
    rho, p = stats.pearsonr(both[c.question_a], both[c.question_b])
    z, h = np.arctanh(rho), stats.norm.ppf(0.975) / np.sqrt(len(both) - 3)
    worst('r', c.r, rho); worst('r_p', c.p, p)
    worst('r_interval', [c.low, c.high], [np.tanh(z - h), np.tanh(z + h)])

anova = pd.read_csv(out + '/anova.csv')
pairs = pd.read_csv(out + '/pairs.csv')
mixed = pd.read_csv(out + '/mixed-model.csv')
diff['tukey_reject_mismatches'] = 0
diff['tukey_rejections'] = 0
for _, a in anova.iterrows():
    q = r[r.question == a.question]
    f, p = stats.f_oneway(*[g.score.to_numpy() for _, g in q.groupby('condition')])
    worst('anova_f', a.f, f); worst('anova_p', a.p, p)
    t = pairwise_tukeyhsd(q.score.to_numpy(), q.condition.to_numpy(), alpha=0.01)
    ours = pairs[(pairs.question == a.question) & (pairs.analysis == 'tukey-hsd')]
    # The unrounded arrays (the summary table rounds to 4 places), pairs in itertools order.
    names = list(itertools.combinations(t.groupsunique, 2))
    for i, (_, o) in enumerate(ours.iterrows()):
        assert (o.condition_a, o.condition_b) == names[i]
        worst('tukey_difference', o.difference, t.meandiffs[i])
        worst('tukey_interval', [o.low, o.high], t.confint[i])
        worst('tukey_p', o.p_adjusted, t.pvalues[i])
        diff['tukey_reject_mismatches'] += int(bool(o.significant) != bool(t.reject[i]))
        diff['tukey_rejections'] += int(bool(t.reject[i]))
    model = sm.MixedLM.from_formula(
        'score ~ 0 + C(condition)', groups=np.ones(len(q)), re_formula='0',
        vc_formula={'participant': '0 + C(participant)', 'video': '0 + C(video)'},
        data=q.reset_index(drop=True))
    fit = model.fit(reml=True, method=['lbfgs'])
    m = mixed[mixed.question == a.question].set_index('term').estimate
    worst('mixed_beta', [m['C1'], m['C2'], m['C3'], m['C4']], fit.fe_params.to_numpy())
    vc = dict(zip(model.exog_vc.names, fit.vcomp))
    worst('mixed_variance', [m['variance_participant'], m['variance_video'],
                             m['variance_residual']],
          [vc['participant'], vc['video'], fit.scale])
    worst('mixed_llf', m['reml_log_likelihood'], fit.llf)
print(json.dumps(diff))
)";

class StudyAnalyse : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir("study_analyse");
    write_study_files(dir_->path());
    plain_ = run_checked(lasyn_command(
        "study analyse --ratings " + (*dir_ / "ratings.csv").string() + " --participants " +
        (*dir_ / "participants.csv").string() + " --out " + (*dir_ / "plain").string()));
  }
  static void TearDownTestSuite() { delete dir_; }
  static ScratchDir* dir_;
  static std::string plain_;
};
ScratchDir* StudyAnalyse::dir_ = nullptr;
std::string StudyAnalyse::plain_;

TEST_F(StudyAnalyse, WritesEveryTableFigureAndTheReport) {
  for (const char* file :
       {"participant-summary.csv", "screening.csv", "means.csv", "correlations.csv", "anova.csv",
        "pairs.csv", "mixed-model.csv", "figure5.svg", "report.html"})
    EXPECT_TRUE(fs::is_regular_file(*dir_ / "plain" / file)) << file;
  EXPECT_THAT(plain_, HasSubstr("Thirty participants (20 male, 10 female, aged 19 to 48 with "
                                "mean age 33.5), " +
                                std::to_string(kParticipants * kPerParticipant * 3) + " scores"));
  EXPECT_THAT(plain_, HasSubstr("significant at 99 %: Tukey HSD "));
  const CsvTable means(read_file(*dir_ / "plain" / "means.csv"), "means.csv");
  EXPECT_EQ(means.rows(), 12u);
}

TEST_F(StudyAnalyse, AgreesWithScipyAndStatsmodels) {
  if (oracle_missing(missing_python_modules({"numpy", "pandas", "scipy", "statsmodels"}))) return;
  const auto r = testing_support::run_python_script(*dir_ / "oracle.py", kOracle,
                                                    {*dir_ / "ratings.csv", *dir_ / "plain"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto d = nlohmann::json::parse(r.out);
  EXPECT_EQ(d["n"], 0);
  EXPECT_LT(d["mean"], 1e-12);
  EXPECT_LT(d["sd"], 1e-12);
  EXPECT_LT(d["se"], 1e-12);
  EXPECT_LT(d["t_interval"], 1e-10);
  EXPECT_LT(d["bounded_interval"], 1e-9);
  EXPECT_LT(d["r"], 1e-12);
  EXPECT_LT(d["r_p"], 1e-12);
  EXPECT_LT(d["r_interval"], 1e-10);
  EXPECT_LT(d["anova_f"], 1e-9);
  EXPECT_LT(d["anova_p"], 1e-12);
  EXPECT_LT(d["tukey_difference"], 1e-12);
  EXPECT_LT(d["tukey_interval"], 1e-10);
  EXPECT_LT(d["tukey_p"], 1e-10);
  EXPECT_EQ(d["tukey_reject_mismatches"], 0);
  EXPECT_GE(d["tukey_rejections"], 6);  // the effects are the paper's: most pairs differ
  // Both optimisers stop at a tolerance of their own (measured: 6e-7 on the means, 6e-6 on
  // the variances, 2e-8 on the REML log-likelihood).
  EXPECT_LT(d["mixed_beta"], 1e-5);
  EXPECT_LT(d["mixed_variance"], 1e-4);
  EXPECT_LT(d["mixed_llf"], 1e-6);
  std::cout << "largest differences from scipy/statsmodels: " << d.dump() << "\n";
}

TEST_F(StudyAnalyse, ScreensOutWhomTheRulesName) {
  const std::string out = run_checked(
      lasyn_command("study analyse --ratings " + (*dir_ / "ratings.csv").string() +
                    " --participants " + (*dir_ / "participants.csv").string() + " --out " +
                    (*dir_ / "screened").string() + " --exclude trapping,straightlining=0.15"));
  EXPECT_THAT(out, HasSubstr("Twenty-eight participants"));
  const CsvTable screening(read_file(*dir_ / "screened" / "screening.csv"), "screening.csv");
  ASSERT_EQ(screening.rows(), 2u);
  EXPECT_EQ(screening.text(0, "participant"), "7");
  EXPECT_EQ(screening.text(0, "rule"), "trapping");
  EXPECT_EQ(screening.text(1, "participant"), "11");
  EXPECT_EQ(screening.text(1, "rule"), "straightlining");
  EXPECT_EQ(screening.text(1, "ratings"), std::to_string(3 * kPerParticipant));
  const CsvTable means(read_file(*dir_ / "screened" / "means.csv"), "means.csv");
  int n = 0;
  for (std::size_t row = 0; row < means.rows(); ++row) n += int(means.number(row, "n"));
  EXPECT_EQ(n, (kParticipants - 2) * kPerParticipant * 3);
}

TEST_F(StudyAnalyse, NamesBadInputAndLeavesNothingBehind) {
  const fs::path bad = *dir_ / "bad.csv", out = *dir_ / "never";
  write_file(bad, "participant,video,condition,question,score\n1,v1,C1,Q1,7\n");
  auto r = run_command(
      lasyn_command("study analyse --ratings " + bad.string() + " --out " + out.string()));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err, HasSubstr("participant 1 scored 7 on Q1, outside its scale 0..4"));
  r = run_command(lasyn_command("study analyse --ratings " + bad.string() + " --out " +
                                out.string() + " --exclude kurtosis"));
  EXPECT_THAT(r.err, HasSubstr("--exclude: unknown rule 'kurtosis'"));
  r = run_command(lasyn_command("study analyse --out " + out.string()));
  EXPECT_THAT(r.err, HasSubstr("give either --study or --ratings"));
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(StudyAnalyse, ReportLoadsInChromiumWithItsFigure) {
  if (oracle_missing(missing_programs({testing_support::kChromium}))) return;
  const std::string url = "file://" + (*dir_ / "plain" / "report.html").string();
  const auto dom =
      run_command(chromium_command(*dir_ / "profile-dom", "--dump-dom " + shell_quoted(url)));
  ASSERT_EQ(dom.exit_code, 0) << output_tail(dom.err);
  ASSERT_EQ(root_attribute(dom.out, "data-checked"), "yes") << output_tail(dom.out);
  EXPECT_EQ(root_attribute(dom.out, "data-errors"), "");
  EXPECT_EQ(root_attribute(dom.out, "data-figures"), "1");
  EXPECT_EQ(root_attribute(dom.out, "data-figures-shown"), "1");
  const std::string html = read_file(*dir_ / "plain" / "report.html");
  EXPECT_THAT(html, Not(HasSubstr("src=\"")));  // nothing loaded from anywhere
  EXPECT_THAT(html, Not(HasSubstr("href=\"http")));
  const fs::path shot = *dir_ / "analysis.png";
  const auto s = run_command(chromium_command(
      *dir_ / "profile-shot",
      "--hide-scrollbars --window-size=1280,1600 --screenshot=" + shot.string() + " " + url));
  ASSERT_EQ(s.exit_code, 0) << output_tail(s.err);
  const auto ink = testing_support::screenshot_ink(shot);
  EXPECT_GT(ink.inked, 0.01);
  EXPECT_LT(ink.inked, 0.6);
  EXPECT_GT(ink.colours, 50u);
  if (const char* keep = std::getenv("LASYN_KEEP_REPORT")) {
    fs::create_directories(keep);
    fs::copy_file(shot, fs::path(keep) / shot.filename(), fs::copy_options::overwrite_existing);
  }
}

}  // namespace
}  // namespace lasyn
