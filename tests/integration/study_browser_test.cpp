// `lasyn study serve` in a real browser: two participants, each driven by
// tests/integration/study_browser.py through Debian's headless Chromium (chromedriver and
// python3-selenium) from consent to the completion code, one at desktop size (1280x800) and
// one as a 375x667 phone who reloads the page halfway through test video 2. Both must get the
// design's code, with the H.264/AAC stimuli really decoded, no console error (CSP violations
// included), every page laid out inside the viewport and photographed (non-blank PNGs), and the
// export must hold exactly what they answered: 2 x 2 test videos x 3 questions, the practice
// video's ratings apart, the HTML and non-ASCII comment byte for byte, both finished, and the
// reloaded video counted as played twice and rated once.
//
// LASYN_KEEP_SCREENSHOTS=DIR keeps the screenshots for a person to look at.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <tuple>

#include "core/files.hpp"
#include "formats/stimulus_manifest.hpp"
#include "render/film/png_file.hpp"
#include "tests/support/command.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/run_quick_fixture.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/support/study_server_process.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;
using testing_support::CommandResult;
using testing_support::lasyn_command;
using testing_support::lasyn_source_dir;
using testing_support::missing_programs;
using testing_support::missing_python_modules;
using testing_support::oracle_missing;
using testing_support::run_checked;
using testing_support::run_command;
using testing_support::run_quick_fixture;
using testing_support::ScratchDir;
using testing_support::shell_quoted;
using testing_support::StudyServerProcess;

constexpr const char* kCode = "LASYN-TEST-CODE";
// What study_browser.py types into the post-questionnaire's comment box.
constexpr const char* kComment = "<b>bold</b> & caf\u00e9 \u263a";
constexpr int kVideos = 2, kPracticeVideos = 1, kQuestions = 3;
// /usr/bin/python3, not the first python3 on PATH: the oracle check looks for selenium there,
// and that is where Debian's python3-selenium is (a pyenv or venv python3 may lack it).
constexpr const char* kPython = "/usr/bin/python3";
// One participant takes ~45 s (three ~9 s videos, one of them partly twice); a hung browser
// must not hold the test for ever.
constexpr int kBrowserSeconds = 300;

// One participant's visit: how the script is run, and what it said.
struct Visit {
  std::string name;
  int width, height;
  int reload_at_video;  // 0: no reload
  CommandResult result;
  nlohmann::json report;
};

std::string browser_command(const Visit& v, const std::string& url, const fs::path& shots) {
  std::string command =
      "timeout " + std::to_string(kBrowserSeconds) + " " + kPython + " " +
      shell_quoted((lasyn_source_dir() / "tests/integration/study_browser.py").string()) +
      " --url " + shell_quoted(url + "/") + " --screenshots " + shell_quoted(shots.string()) +
      " --size " + std::to_string(v.width) + "x" + std::to_string(v.height) + " --name " + v.name;
  if (v.reload_at_video > 0) command += " --reload-at-video " + std::to_string(v.reload_at_video);
  return command;
}

// The rows of an exported CSV file as JSON objects (column -> text), read by Python's csv
// module so that quoted fields (the user agents hold commas) are read by the book.
nlohmann::json read_csv(const fs::path& file) {
  const std::string out = run_checked(std::string(kPython) +
                                      " -c 'import csv, json, sys; "
                                      "print(json.dumps(list(csv.DictReader(open(sys.argv[1], "
                                      "encoding=\"utf-8\", newline=\"\")))))' " +
                                      shell_quoted(file.string()));
  return nlohmann::json::parse(out);
}

// The end of a long text, for failure messages.
std::string tail(const std::string& text) {
  return text.size() > 3000 ? "..." + text.substr(text.size() - 3000) : text;
}

// A page's screenshot: a PNG at least the viewport's size (whole pages are taller), and not
// blank: text, borders and buttons give many colours and a spread of brightness.
void expect_not_blank(const fs::path& png, int width) {
  SCOPED_TRACE(png.string());
  const Image8 image = read_png(png);
  EXPECT_GE(image.width, width);
  std::set<int> colours;
  double sum = 0, sum2 = 0;
  const std::size_t pixels = image.rgb.size() / 3;
  for (std::size_t p = 0; p + 2 < image.rgb.size(); p += 3) {
    const int r = image.rgb[p], g = image.rgb[p + 1], b = image.rgb[p + 2];
    colours.insert(r << 16 | g << 8 | b);
    const double y = 0.299 * r + 0.587 * g + 0.114 * b;
    sum += y;
    sum2 += y * y;
  }
  const double mean = sum / double(pixels), variance = sum2 / double(pixels) - mean * mean;
  // Anti-aliased text alone gives dozens of colours; a blank or one-colour page gives 1 or 2.
  EXPECT_GT(colours.size(), 16u) << "the screenshot is (nearly) blank";
  EXPECT_GT(variance, 1.0) << "the screenshot is (nearly) one flat colour";
}

TEST(StudyInABrowser, TwoParticipantsFromConsentToTheCompletionCode) {
  if (oracle_missing(missing_programs({"/usr/bin/chromium", "/usr/bin/chromedriver"}) +
                     missing_python_modules({"selenium"})))
    return;
  ScratchDir dir("study_browser");
  const fs::path stimuli = run_quick_fixture() / "out/stimuli";
  const StimulusManifest manifest = read_stimulus_manifest(stimuli / "manifest.json");
  ASSERT_FALSE(manifest.videos.empty());
  const StimulusRecord& practice = manifest.videos.front();

  // Two test videos and one practice video each keep the run short (~9 s a video).
  write_file(
      dir / "design.json",
      nlohmann::json{
          {"videos_per_participant", kVideos},
          {"training", {{{"condition", practice.condition}, {"utterance", practice.utterance}}}},
          {"completion", {{"code", kCode}, {"redirect", ""}}}}
          .dump());
  const fs::path study = dir / "study", shots = dir / "screenshots", exported = dir / "export";
  run_checked(lasyn_command("study init --stimuli " + shell_quoted(stimuli.string()) + " --out " +
                            shell_quoted(study.string()) + " --design " +
                            shell_quoted((dir / "design.json").string())));

  std::vector<Visit> visits = {{"desktop", 1280, 800, 0, {}, {}}, {"phone", 375, 667, 2, {}, {}}};
  {
    StudyServerProcess server(study, dir / "serve.log");
    // The two participants at once, as on a live study (and in half the time).
    std::vector<std::thread> threads;
    for (Visit& v : visits)
      threads.emplace_back([&v, &server, &shots] {
        try {
          v.result = run_command(browser_command(v, server.url(), shots));
        } catch (const std::exception& e) {  // escaping a thread, it would end the process
          v.result.err = e.what();
        }
      });
    for (std::thread& t : threads) t.join();
    for (Visit& v : visits) {
      SCOPED_TRACE(v.name);
      // The script prints its report even when a check fails, so the report comes first.
      v.report = nlohmann::json::parse(v.result.out, nullptr, false);
      ASSERT_FALSE(v.report.is_discarded())
          << "study_browser.py printed no report (exit " << v.result.exit_code << ", 124 is the "
          << kBrowserSeconds << " s timeout): " << tail(v.result.err) << tail(v.result.out);
      ASSERT_EQ(v.result.exit_code, 0) << tail(v.result.err) << "\nserver log:\n"
                                       << tail(server.log());
    }
  }

  for (const Visit& v : visits) {
    SCOPED_TRACE(v.name);
    const nlohmann::json& r = v.report;
    EXPECT_EQ(r.value("completion_code", ""), kCode);
    // Whether this Chromium plays the stimuli at all: Debian's build has the proprietary codecs.
    EXPECT_TRUE(r.value("can_play_type", "") == "probably" ||
                r.value("can_play_type", "") == "maybe")
        << "canPlayType: " << r["can_play_type"];
    EXPECT_TRUE(r.value("decoded", false)) << "the H.264/AAC stimuli were not decoded";
    EXPECT_EQ(r["video_size"], nlohmann::json::array({64, 48}));
    EXPECT_EQ(r.value("videos", 0), kVideos);
    EXPECT_EQ(r.value("practice_videos", 0), kPracticeVideos);
    EXPECT_TRUE(r["console_errors"].empty()) << r["console_errors"].dump(1);
    if (v.reload_at_video > 0) {
      EXPECT_EQ(r.value("reloaded_at_video", 0), v.reload_at_video);
    }

    // Every page was photographed.
    std::set<std::string> taken;
    for (const auto& path : r["screenshots"])
      taken.insert(fs::path(path.get<std::string>()).filename().string());
    std::vector<std::string> steps = {
        "consent",         "pre_questionnaire",  "instructions", "practice1-playing",
        "practice1-rated", "video1-playing",     "video1-rated", "video2-playing",
        "video2-rated",    "post_questionnaire", "done"};
    if (v.reload_at_video > 0)
      steps.push_back("video" + std::to_string(v.reload_at_video) + "-after-reload");
    for (const std::string& step : steps)
      EXPECT_TRUE(taken.count(v.name + "-" + step + ".png")) << step;
    for (const auto& path : r["screenshots"]) expect_not_blank(path.get<std::string>(), v.width);
  }
  if (const char* keep = std::getenv("LASYN_KEEP_SCREENSHOTS")) {
    fs::create_directories(keep);
    fs::copy(shots, keep, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  }

  // The export holds what the two participants did, no more, no less.
  run_checked(lasyn_command("study export --study " + shell_quoted(study.string()) + " --out " +
                            shell_quoted(exported.string())));
  const nlohmann::json ratings = read_csv(exported / "ratings.csv");
  const nlohmann::json training = read_csv(exported / "training-ratings.csv");
  const nlohmann::json participants = read_csv(exported / "participants.csv");
  const nlohmann::json comments = read_csv(exported / "comments.csv");

  ASSERT_EQ(ratings.size(), std::size_t(2 * kVideos * kQuestions)) << ratings.dump(1);
  // participant -> its test videos by position; (participant, video) -> how often it was played;
  // (participant, position, question) -> score.
  std::map<std::string, std::map<int, std::string>> videos_of;
  std::map<std::pair<std::string, std::string>, std::string> plays;
  std::map<std::tuple<std::string, int, std::string>, std::string> scores;
  for (const auto& row : ratings) {
    EXPECT_EQ(row["kind"], "test");
    EXPECT_EQ(row["ended"], "true");
    const std::string participant = row["participant"], video = row["video"];
    const int position = std::stoi(row["position"].get<std::string>());
    videos_of[participant][position] = video;
    plays[{participant, video}] = row["plays"];
    scores[{participant, position, row["question"]}] = row["score"];
  }
  EXPECT_EQ(videos_of.size(), 2u);
  for (const auto& [participant, videos] : videos_of) {
    ASSERT_EQ(videos.size(), std::size_t(kVideos)) << participant;
    // study_browser.py gives test video k the scores (k + i) % 5 for question i = 0, 1, 2:
    // every score is stored against the video and the question it was given for.
    int k = 1;
    for (const auto& entry : videos) {
      const int position = entry.first;
      for (int i = 0; i < kQuestions; ++i) {
        const auto key = std::make_tuple(participant, position, "Q" + std::to_string(i + 1));
        EXPECT_EQ(scores[key], std::to_string((k + i) % 5))
            << participant << " video " << k << " Q" << i + 1;
      }
      ++k;
    }
  }
  // The reload in the phone's video 2 restarted it: that one video was played twice; nothing
  // else was.
  std::size_t played_twice = 0;
  for (const auto& [key, count] : plays) {
    EXPECT_TRUE(count == "1" || count == "2") << key.first << " " << key.second << ": " << count;
    played_twice += count == "2";
  }
  EXPECT_EQ(played_twice, 1u);

  ASSERT_EQ(training.size(), std::size_t(2 * kPracticeVideos * kQuestions)) << training.dump(1);
  for (const auto& row : training) {
    EXPECT_EQ(row["kind"], "training");
    // The practice video's scores: (1 + i + 2) % 5.
    const int i = std::stoi(row["question"].get<std::string>().substr(1)) - 1;
    EXPECT_EQ(row["score"], std::to_string((3 + i) % 5)) << row.dump();
    EXPECT_EQ(row["condition"], practice.condition);
    EXPECT_EQ(row["utterance"], practice.utterance);
  }

  ASSERT_EQ(participants.size(), 2u) << participants.dump(1);
  for (const auto& row : participants) {
    EXPECT_EQ(row["status"], "finished") << row.dump();
    EXPECT_EQ(row["rated"], std::to_string(kVideos)) << row.dump();
    EXPECT_EQ(row["post_eyes"], "often") << row.dump();  // one answer of each questionnaire
    EXPECT_EQ(row["pre_gender"], "male") << row.dump();  // chosen with the keyboard alone
  }

  ASSERT_EQ(comments.size(), 2u) << comments.dump(1);
  for (const auto& row : comments) {
    EXPECT_EQ(row["questionnaire"], "post");
    EXPECT_EQ(row["field"], "comment");
    EXPECT_EQ(row["text"], kComment);
  }
}

}  // namespace
}  // namespace lasyn
