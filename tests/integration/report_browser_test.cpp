// `lasyn run --quick` (every stage on an 8-laugh demo corpus at 64 x 48 pixels) and its report
// (report.html): a rerun skips every stage; the page must refer to nothing outside
// itself but the run's own files, be the same bytes when written again, quote the scores the
// synth stage printed, name a missing required file, say so for missing optional inputs, and
// load in a real browser (Debian's headless chromium) with every figure laid out, every
// thumbnail decoded and no script error, and a screenshot that is not blank.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "core/error.hpp"
#include "core/files.hpp"
#include "report/run_report.hpp"
#include "tests/support/command.hpp"
#include "tests/support/headless_chromium.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/run_quick_fixture.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::missing_programs;
using testing_support::oracle_missing;

namespace fs = std::filesystem;
using testing::HasSubstr;
using testing::Not;
using testing_support::chromium_command;
using testing_support::CommandResult;
using testing_support::kChromium;
using testing_support::kChromiumSeconds;
using testing_support::lasyn_command;
using testing_support::output_tail;
using testing_support::root_attribute;
using testing_support::run_checked;
using testing_support::run_command;
using testing_support::run_quick_fixture;
using testing_support::ScratchDir;
using testing_support::screenshot_ink;
using testing_support::ScreenshotInk;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Every value of attribute `name` (src, href) in the page.
std::vector<std::string> attribute_values(const std::string& html, const std::string& name) {
  std::vector<std::string> values;
  const std::regex pattern("\\s" + name + "=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), pattern);
       it != std::sregex_iterator(); ++it)
    values.push_back((*it)[1]);
  return values;
}

// The cells of the first table row of section `section` whose first cell is `first`.
std::string first_row(const std::string& html, const std::string& section,
                      const std::string& first) {
  const std::size_t at =
      html.find("<tr><td>" + first + "</td>", html.find("<section id=\"" + section + "\">"));
  if (at == std::string::npos) return "";
  return html.substr(at, html.find("</tr>", at) - at);
}

// "synthesized (HSMM)" / "neutral face" marker RMSE of `set` as `lasyn synth` printed it.
std::string printed_rmse(const std::string& out, const std::string& set, const std::string& row) {
  const std::size_t block = out.find("against the originals, " + set + " (");
  const std::size_t line = out.find(row, block);
  if (block == std::string::npos || line == std::string::npos) return "(not printed)";
  char value[32] = {};
  std::sscanf(out.c_str() + line + row.size(), "%31s", value);
  return value;
}

class RunReport : public testing::Test {
 protected:
  // `lasyn run --quick` makes the run (every stage, as the README's main job does).
  static void SetUpTestSuite() {
    shared_ = new fs::path(run_quick_fixture());
    dir_ = new ScratchDir("run_report");
    *synth_output_ = read_file(*shared_ / "run.out");
    const nlohmann::json manifest =
        nlohmann::json::parse(read_file(out() / "stimuli/manifest.json"));
    ASSERT_FALSE(manifest["stimuli"].empty());
    *grid_laugh_ = manifest["stimuli"][0]["utterance"].get<std::string>();
    std::set<std::string> laughs;
    for (const auto& row : manifest["stimuli"]) laughs.insert(row["utterance"].get<std::string>());
    laughs_ = laughs.size();
    videos_ = manifest["stimuli"].size();
    *html_ = read_file(out() / "report.html");
  }
  static void TearDownTestSuite() {
    delete shared_;
    delete dir_;
    delete html_;
    delete synth_output_;
    delete grid_laugh_;
  }

  static fs::path out() { return *shared_ / "out"; }
  // A copy of the run, to break.
  static fs::path copy_of_run(const std::string& name) {
    const fs::path copy = dir_->path() / name;
    fs::remove_all(copy);
    fs::copy(out(), copy, fs::copy_options::recursive);
    fs::remove(copy / "report.html");
    return copy;
  }

  static fs::path* shared_;
  static ScratchDir* dir_;
  static std::string* html_;
  static std::string* synth_output_;
  static std::string* grid_laugh_;
  static std::size_t laughs_, videos_;
};

fs::path* RunReport::shared_ = nullptr;
ScratchDir* RunReport::dir_ = nullptr;
std::string* RunReport::html_ = new std::string;
std::string* RunReport::synth_output_ = new std::string;
std::string* RunReport::grid_laugh_ = new std::string;
std::size_t RunReport::laughs_ = 0, RunReport::videos_ = 0;

TEST_F(RunReport, RefersToNothingOutsideTheRun) {
  const std::string& html = *html_;
  ASSERT_FALSE(html.empty());
  for (const char* scheme : {"http:", "https:", "file:", "ftp:", "<link", "@import", "<iframe"})
    EXPECT_THAT(html, Not(HasSubstr(scheme)));
  for (const std::string& src : attribute_values(html, "src"))
    EXPECT_TRUE(src.starts_with("data:image/png;base64,")) << src.substr(0, 60);
  std::size_t relative_links = 0;
  for (const std::string& href : attribute_values(html, "href")) {
    if (href.starts_with("#")) {
      EXPECT_THAT(html, HasSubstr("id=\"" + href.substr(1) + "\"")) << href;
      continue;
    }
    EXPECT_EQ(href.find(':'), std::string::npos) << href;
    EXPECT_FALSE(href.starts_with("/")) << href;
    EXPECT_EQ(href.find(".."), std::string::npos) << href;
    EXPECT_TRUE(fs::is_regular_file(out() / href)) << href;
    ++relative_links;
  }
  // Each video, each grid's video and contact sheet (--quick makes two grids), and the
  // simulated study's analysis.
  EXPECT_EQ(relative_links, videos_ + 2 * 2 + 1);
  EXPECT_THAT(html, HasSubstr("href=\"simulated-analysis/report.html\""));
  EXPECT_THAT(html, HasSubstr("href=\"stimuli/grids/" + *grid_laugh_ + ".png\""));
  EXPECT_EQ(html.find("url("), html.find("url(#"));  // only references inside the page
}

TEST_F(RunReport, HoldsTheFiguresTablesAndScores) {
  const std::string& html = *html_;
  // 2 PCA curves, the cluster plot, 2 trajectories for each of 2 laughs, 2 voice curves, and
  // the simulated study's Figure 5.
  EXPECT_EQ(count(html, "<svg class=\"figure\""), 10u);
  EXPECT_EQ(root_attribute(html, "data-figures"), "10");
  EXPECT_THAT(html, HasSubstr("Simulated raters"));
  EXPECT_EQ(count(html, "<img "), 4 * laughs_);
  EXPECT_EQ(root_attribute(html, "data-images"), std::to_string(4 * laughs_));
  // Inlined figures keep their ids apart.
  std::set<std::string> ids;
  for (const std::string& id : attribute_values(html, "id"))
    EXPECT_TRUE(ids.insert(id).second) << "duplicate id " << id;
  for (const char* part :
       {"The run", "Corpus", "Visual analysis", "Clustering against the ground truth",
        "Trajectories: original against synthesized", "Objective scores", "Voice training",
        "Stimuli", "stage", "stimuli"})
    EXPECT_THAT(html, HasSubstr(part));
  EXPECT_THAT(html, HasSubstr("<td>64 x 48, 1 spp, 10 fps (--quick)</td>"));
  // The RMSEs pooled from scores.csv are the ones `lasyn synth` printed.
  for (const char* set : {"train", "held-out"}) {
    const std::string row = first_row(html, "scores", set);
    EXPECT_THAT(
        row, HasSubstr("<td>" + printed_rmse(*synth_output_, set, "synthesized (HSMM)") + "</td>"))
        << set << ": " << row;
    EXPECT_THAT(row,
                HasSubstr("<td>" + printed_rmse(*synth_output_, set, "neutral face") + "</td>"))
        << set << ": " << row;
  }
}

TEST_F(RunReport, ARerunSkipsEveryStageAndSaysSo) {
  const fs::path copy = copy_of_run("rerun");
  const CommandResult r = run_command(lasyn_command("run --quick --out " + copy.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* stage : {"corpus", "prepare", "train", "synth"})
    EXPECT_THAT(r.out, HasSubstr(std::string("== ") + stage + ": up to date\n"));
  EXPECT_THAT(r.out,
              HasSubstr(", 0 videos written, " + std::to_string(videos_) + " already up to date"));
  for (const auto& entry : fs::directory_iterator(copy / "stimuli" / "C1"))
    EXPECT_EQ(read_file(entry.path()),
              read_file(out() / "stimuli" / "C1" / entry.path().filename()));
  const std::string html = read_file(copy / "report.html");
  EXPECT_EQ(count(html, "skipped (outputs up to date)"), 6u);
}

TEST_F(RunReport, IsTheSameBytesWhenWrittenAgain) {
  const fs::path copy = copy_of_run("again");
  write_run_report(WorkLayout::of_run(copy, std::nullopt));
  EXPECT_TRUE(read_file(copy / "report.html") == *html_);
}

TEST_F(RunReport, NamesAMissingRequiredFile) {
  const fs::path copy = copy_of_run("broken");
  fs::remove(copy / "work" / "visual" / "summary.json");
  try {
    write_run_report(WorkLayout::of_run(copy, std::nullopt));
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr((copy / "work" / "visual" / "summary.json").string()));
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(copy / "report.html"));
  EXPECT_THROW(write_run_report(WorkLayout::of_run(dir_->path() / "nothing", std::nullopt)), Error);
}

TEST_F(RunReport, SaysSoWhenOptionalInputsAreMissing) {
  const fs::path copy = copy_of_run("partial");
  fs::remove_all(copy / "stimuli" / "grids");
  const fs::path summary = copy / "work" / "visual" / "summary.json";
  nlohmann::json j = nlohmann::json::parse(read_file(summary));
  j.erase("truth");
  write_file(summary, j.dump(2));
  write_run_report(WorkLayout::of_run(copy, std::nullopt));
  const std::string html = read_file(copy / "report.html");
  EXPECT_THAT(html, HasSubstr("No ground truth in this corpus"));
  EXPECT_THAT(html, Not(HasSubstr("stimuli/grids/")));
  EXPECT_EQ(count(html, "<td><span class=\"small\">none</span></td>"), laughs_);
}

// A user's corpus lives where they keep it: `lasyn run --corpus DIR` reads it there, writes
// nothing into it and nothing of it into OUT, and the report draws its trajectories from it.
TEST(RunOnAGivenCorpus, ReadsTheCorpusWhereItIs) {
  ScratchDir dir("run_given_corpus");
  const fs::path corpus = dir / "elsewhere" / "laughs", out = dir / "run";
  run_checked(lasyn_command("corpus --out " + corpus.string() + " --utterances 5"));
  const std::string before = read_file(corpus / "corpus.json");
  const CommandResult r = run_command(
      lasyn_command("run --quick --corpus " + corpus.string() + " --out " + out.string()));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(out / "corpus"));
  EXPECT_EQ(read_file(corpus / "corpus.json"), before);
  EXPECT_EQ(std::distance(fs::directory_iterator(corpus), fs::directory_iterator()), 5);
  const std::string html = read_file(out / "report.html");
  EXPECT_THAT(html, HasSubstr("<h1>lasyn run: " + corpus.string() + "</h1>"));
  EXPECT_THAT(html, HasSubstr("Trajectories: original against synthesized"));
  EXPECT_GE(count(html, "id=\"trajectory-"), 2u);
  for (const std::string& href : attribute_values(html, "href")) {
    if (!href.starts_with("#")) {
      EXPECT_TRUE(fs::is_regular_file(out / href)) << href;
    }
  }
}

TEST_F(RunReport, LoadsInChromiumWithEveryFigureShown) {
  if (oracle_missing(missing_programs({kChromium}))) return;
  const std::string url = "file://" + (out() / "report.html").string();
  const auto dom = run_command(chromium_command(dir_->path() / "profile-dom", "--dump-dom " + url));
  ASSERT_EQ(dom.exit_code, 0) << "chromium --dump-dom failed or timed out (exit " << dom.exit_code
                              << ", 124 is the " << kChromiumSeconds
                              << " s timeout): " << output_tail(dom.err);
  ASSERT_EQ(root_attribute(dom.out, "data-checked"), "yes")
      << "the page's load check did not run: " << output_tail(dom.out);
  EXPECT_EQ(root_attribute(dom.out, "data-errors"), "");
  EXPECT_EQ(root_attribute(dom.out, "data-figures-shown"), "10");
  EXPECT_EQ(root_attribute(dom.out, "data-images-decoded"), std::to_string(4 * laughs_));

  const fs::path shot = dir_->path() / "report-screenshot.png";
  const auto s = run_command(chromium_command(
      dir_->path() / "profile-shot",
      "--hide-scrollbars --window-size=1280,2000 --screenshot=" + shot.string() + " " + url));
  ASSERT_EQ(s.exit_code, 0) << "chromium --screenshot failed or timed out: " << output_tail(s.err);
  const ScreenshotInk ink = screenshot_ink(shot);
  EXPECT_EQ(ink.width, 1280);
  EXPECT_EQ(ink.height, 2000);
  EXPECT_GT(ink.inked, 0.01) << "the screenshot is nearly blank";
  EXPECT_LT(ink.inked, 0.6) << "the screenshot is nearly all dark";
  EXPECT_GT(ink.colours, 50u) << "text, tables and plots give many colours";
  // LASYN_KEEP_REPORT=DIR keeps the page and its screenshot for a person to look at.
  if (const char* keep = std::getenv("LASYN_KEEP_REPORT")) {
    fs::create_directories(keep);
    fs::copy_file(shot, fs::path(keep) / shot.filename(), fs::copy_options::overwrite_existing);
    fs::copy_file(out() / "report.html", fs::path(keep) / "report.html",
                  fs::copy_options::overwrite_existing);
  }
}

}  // namespace
}  // namespace lasyn
