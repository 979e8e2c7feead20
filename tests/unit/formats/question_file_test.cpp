#include "formats/question_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <random>
#include <set>

#include "core/error.hpp"
#include "core/files.hpp"
#include "formats/laughter_context.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/unit/formats/label_sequences.hpp"

namespace lasyn {
namespace {
using testing_support::ScratchDir;

using ::testing::HasSubstr;

std::string parse_error(std::string_view text) {
  try {
    parse_question_file(text, "q.hed");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for: " << text;
  return {};
}

TEST(QuestionFile, ParsesQuestionsCommentsAndSpacing) {
  const auto questions = parse_question_file(
      "# laughter questions\n"
      "\n"
      "QS \"C-L\" {*-L+*}\r\n"
      "  \t# indented comment\n"
      "  QS  \"Pos_in_bout_fw<=2\"{ *@1_* ,\t*@2_* }  \n"
      "QS \"C-?\" {*-?+*,*-??+*}",
      "q.hed");
  ASSERT_EQ(questions.size(), 3u);
  EXPECT_EQ(questions[0], (HtsQuestion{"C-L", {"*-L+*"}}));
  EXPECT_EQ(questions[1], (HtsQuestion{"Pos_in_bout_fw<=2", {"*@1_*", "*@2_*"}}));
  EXPECT_EQ(questions[2], (HtsQuestion{"C-?", {"*-?+*", "*-??+*"}}));
  EXPECT_TRUE(parse_question_file("", "q.hed").empty());
  EXPECT_TRUE(parse_question_file("#\n \n", "q.hed").empty());
}

TEST(QuestionFile, ErrorsNameTheLine) {
  EXPECT_EQ(parse_error("QS \"a\" {x}\nQS \"b\" {y}\nQS \"a\" {z}\n"),
            "q.hed:3: question 'a' is already defined on line 1");
  EXPECT_EQ(parse_error("# c\nTB 0 \"x\" {*}\n"),
            "q.hed:2: expected a question 'QS \"NAME\" {PATTERN,...}'");
  EXPECT_THAT(parse_error("QS C-L {*-L+*}"), HasSubstr("q.hed:1: expected '\"' before"));
  EXPECT_THAT(parse_error("QS \"C-L {*-L+*}"), HasSubstr("q.hed:1: question name has no closing"));
  EXPECT_THAT(parse_error("\nQS \"\" {a}"), HasSubstr("q.hed:2: question name is empty"));
  EXPECT_THAT(parse_error("QS \"a b\" {a}"), HasSubstr("q.hed:1: question name 'a b' holds"));
  EXPECT_THAT(parse_error("QS \"a\" {}"), HasSubstr("q.hed:1: empty pattern"));
  EXPECT_THAT(parse_error("QS \"a\" {p,}"), HasSubstr("q.hed:1: empty pattern"));
  EXPECT_THAT(parse_error("QS \"a\" {p q}"), HasSubstr("q.hed:1: expected '}' or ','"));
  EXPECT_THAT(parse_error("QS \"a\" {p"), HasSubstr("q.hed:1: expected '}' or ','"));
  EXPECT_THAT(parse_error("QS \"a\" {\"p\"}"), HasSubstr("q.hed:1: pattern '\"p\"' holds a '\"'"));
  EXPECT_THAT(parse_error("QS \"a\" {p{}"), HasSubstr("q.hed:1: pattern 'p{' holds a '{'"));
  EXPECT_THAT(parse_error("QS \"a\" p"), HasSubstr("q.hed:1: expected '{' after"));
  EXPECT_THAT(parse_error("QS \"a\" {p} x"), HasSubstr("q.hed:1: unexpected 'x' after '}'"));
  EXPECT_THAT(parse_error(std::string("QS \"a\" {p\x01q}", 13)), HasSubstr("control character"));
}

TEST(QuestionFile, FormatRoundTripsAndRejectsWhatParseWould) {
  const std::vector<HtsQuestion> questions = {{"C-L", {"*-L+*"}},
                                              {"Pos_in_bout_fw<=2", {"*@1_*", "*@2_*"}}};
  EXPECT_EQ(format_question_file(questions),
            "QS \"C-L\" {*-L+*}\nQS \"Pos_in_bout_fw<=2\" {*@1_*,*@2_*}\n");
  EXPECT_EQ(parse_question_file(format_question_file(questions), "f"), questions);
  EXPECT_EQ(format_question_file({}), "");
  for (const std::vector<HtsQuestion>& bad : std::vector<std::vector<HtsQuestion>>{
           {{"", {"a"}}},
           {{"a b", {"a"}}},
           {{"a\"", {"a"}}},
           {{"a", {}}},
           {{"a", {""}}},
           {{"a", {"p,q"}}},
           {{"a", {"p}"}}},
           {{"a", {"p\n"}}},
           {{"a", {"p"}}, {"a", {"q"}}},
       }) {
    EXPECT_THROW(format_question_file(bad), Error) << bad[0].name;
  }
}

TEST(QuestionFile, WritesAtomicallyAndReadsBack) {
  const ScratchDir dir("question_file");
  const std::vector<HtsQuestion> questions = {{"C-B", {"*-B+*"}}, {"In_pause", {"*@x_*"}}};
  write_question_file(dir / "sub" / "questions.hed", questions);
  EXPECT_EQ(read_question_file(dir / "sub" / "questions.hed"), questions);
  EXPECT_THROW(write_question_file(dir / "bad.hed", {{"a", {}}}), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.hed"));
  EXPECT_THAT(
      [&] {
        try {
          read_question_file(dir / "missing.hed");
        } catch (const Error& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      HasSubstr("missing.hed"));
}

// ---- laughter_questions -------------------------------------------------------------------

// Visual and audio utterances: the hand-made ones of laughter_context_test, then pseudo-random
// ones (mt19937's output is fixed by the standard) long enough for multi-digit counts.
std::vector<std::vector<std::string>> training_names() {
  const ContextOptions visual{{"N"}, 0.0}, audio{{"sil"}, 0.2};
  std::vector<std::vector<std::string>> names;
  names.push_back(full_context_names(
      consecutive_labels({{"N", 1}, {"B", 1}, {"L", 1}, {"B", 1}, {"N", 1}}), visual, "v"));
  names.push_back(full_context_names(
      consecutive_labels(
          {{"sil", 0.5}, {"h", 0.1}, {"a", 0.15}, {"sil", 0.1}, {"h", 0.1}, {"hin", 0.4}}),
      audio, "a"));
  names.push_back(full_context_names(consecutive_labels({{"sil", 0.1}}), audio, "s"));
  std::mt19937 rng(7);
  const std::vector<std::string> phones = {"sil", "h", "a", "e", "ax", "hin", "m"};
  const std::vector<std::string> classes = {"N", "B", "L"};
  for (int u = 0; u < 30; ++u) {
    const bool is_audio = u % 2 == 1;
    const auto& alphabet = is_audio ? phones : classes;
    const std::size_t length = 1 + rng() % (u < 25 ? 12 : 45);
    std::vector<std::pair<std::string, double>> units;
    for (std::size_t i = 0; i < length; ++i) {
      units.push_back({alphabet[rng() % alphabet.size()], 0.05 * (1 + rng() % 8)});
    }
    names.push_back(full_context_names(consecutive_labels(units), is_audio ? audio : visual, "r"));
  }
  return names;
}

const std::map<std::string, std::vector<std::string>> kGroups = {
    {"Vowel", {"a", "e", "i", "o", "ax"}}, {"Laugh", {"B", "L"}}};

// The answer a question should give, from its name and the parsed fields alone.
bool expected_answer(const std::string& question, const FullContext& c) {
  if (question == "In_pause") return !c.bout;
  const std::map<std::string, std::function<std::optional<int>(const FullContext&)>> counts = {
      {"Pos_in_bout_fw",
       [](auto& c) { return c.bout ? c.bout->position_fw : std::optional<int>(); }},
      {"Pos_in_bout_bw",
       [](auto& c) { return c.bout ? c.bout->position_bw : std::optional<int>(); }},
      {"Pos_in_utt_fw", [](auto& c) { return std::optional<int>(c.utterance_fw); }},
      {"Pos_in_utt_bw", [](auto& c) { return std::optional<int>(c.utterance_bw); }},
      {"Bout_in_utt_fw", [](auto& c) { return c.bout ? c.bout->bout_fw : std::optional<int>(); }},
      {"Bout_in_utt_bw", [](auto& c) { return c.bout ? c.bout->bout_bw : std::optional<int>(); }},
      {"Units_in_bout", [](auto& c) { return c.bout ? c.bout->bout_units : std::optional<int>(); }},
      {"Units_in_utt", [](auto& c) { return std::optional<int>(c.utterance_units); }},
      {"Bouts_in_utt", [](auto& c) { return std::optional<int>(c.utterance_bouts); }},
  };
  for (const char* op : {"==", "<="}) {
    const std::size_t at = question.find(op);
    if (at == std::string::npos) continue;
    const std::optional<int> value = counts.at(question.substr(0, at))(c);
    const int v = std::stoi(question.substr(at + 2));
    return value && (op[0] == '=' ? *value == v : *value <= v);
  }
  const std::size_t dash = question.find('-');
  const std::vector<std::string> slots = {"LL", "L", "C", "R", "RR"};
  const auto slot = std::find(slots.begin(), slots.end(), question.substr(0, dash)) - slots.begin();
  const std::string& unit = c.units.at(static_cast<std::size_t>(slot));
  const std::string value = question.substr(dash + 1);
  const auto group = kGroups.find(value);
  if (group == kGroups.end()) return unit == value;
  return std::count(group->second.begin(), group->second.end(), unit) > 0;
}

TEST(LaughterQuestions, EveryQuestionAnswersExactlyItsField) {
  const auto utterances = training_names();
  const auto questions = laughter_questions(utterances, kGroups);
  std::size_t checked = 0;
  for (const auto& names : utterances) {
    for (const std::string& name : names) {
      const FullContext c = parse_full_context(name);
      for (const HtsQuestion& q : questions) {
        ASSERT_EQ(hts_question_match(q, name), expected_answer(q.name, c)) << q.name << " " << name;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 50000u);
  EXPECT_EQ(parse_question_file(format_question_file(questions), "q"), questions);
}

TEST(LaughterQuestions, CoversSeenValuesAndCapsTheRanges) {
  const auto utterances = training_names();
  const auto questions = laughter_questions(utterances, kGroups);
  std::map<std::string, std::vector<std::string>> by_name;
  for (const auto& q : questions) by_name[q.name] = q.patterns;
  ASSERT_EQ(by_name.size(), questions.size());
  EXPECT_EQ(by_name.at("C-L"), std::vector<std::string>{"*-L+*"});
  EXPECT_EQ(by_name.at("LL-x"), std::vector<std::string>{"x^*"});
  EXPECT_EQ(by_name.count("C-x"), 0u);
  EXPECT_EQ(by_name.at("R-Laugh"), (std::vector<std::string>{"*+B=*", "*+L=*"}));
  EXPECT_EQ(by_name.at("Pos_in_bout_fw<=2"), (std::vector<std::string>{"*@1_*", "*@2_*"}));
  EXPECT_EQ(by_name.at("Bout_in_utt_bw==2"), std::vector<std::string>{"*_2&*"});
  EXPECT_EQ(by_name.at("Bouts_in_utt==0"), std::vector<std::string>{"*_0"});
  EXPECT_EQ(by_name.at("Bouts_in_utt<=0"), std::vector<std::string>{"*_0"});
  EXPECT_EQ(by_name.at("In_pause"), std::vector<std::string>{"*@x_*"});
  EXPECT_EQ(by_name.at("Pos_in_utt_fw<=20").size(), 20u);
  EXPECT_EQ(by_name.count("Pos_in_utt_fw<=21"), 0u);

  // Every seen value has its equality question, and "<=" stops one below the largest.
  int longest = 0;
  std::set<int> lengths;
  for (const auto& names : utterances) {
    longest = std::max(longest, static_cast<int>(names.size()));
    lengths.insert(static_cast<int>(names.size()));
  }
  ASSERT_GT(longest, 21);
  for (int n : lengths) EXPECT_EQ(by_name.count("Units_in_utt==" + std::to_string(n)), 1u) << n;
  EXPECT_EQ(by_name.count("Pos_in_utt_fw==" + std::to_string(longest)), 1u);
  EXPECT_EQ(by_name.count("Pos_in_utt_fw==" + std::to_string(longest + 1)), 0u);

  // The first questions are the LL slot's, units sorted.
  EXPECT_EQ(questions[0].name, "LL-B");
  EXPECT_EQ(questions[1].name, "LL-L");
  EXPECT_EQ(questions.back().name, "In_pause");
  EXPECT_EQ(laughter_questions(utterances, kGroups), questions);
}

TEST(LaughterQuestions, SmallSetIsExactlyAsDocumented) {
  const auto names =
      full_context_names(consecutive_labels({{"B", 1}, {"N", 1}}), ContextOptions{{"N"}, 0}, "t");
  std::vector<std::string> got;
  for (const auto& q : laughter_questions({names})) got.push_back(q.name);
  EXPECT_EQ(got, (std::vector<std::string>{"LL-B",
                                           "LL-N",
                                           "LL-x",
                                           "L-B",
                                           "L-N",
                                           "L-x",
                                           "C-B",
                                           "C-N",
                                           "R-B",
                                           "R-N",
                                           "R-x",
                                           "RR-B",
                                           "RR-N",
                                           "RR-x",
                                           "Pos_in_bout_fw==1",
                                           "Pos_in_bout_bw==1",
                                           "Pos_in_utt_fw==1",
                                           "Pos_in_utt_fw==2",
                                           "Pos_in_utt_fw<=1",
                                           "Pos_in_utt_bw==1",
                                           "Pos_in_utt_bw==2",
                                           "Pos_in_utt_bw<=1",
                                           "Bout_in_utt_fw==1",
                                           "Bout_in_utt_bw==1",
                                           "Units_in_bout==1",
                                           "Units_in_utt==2",
                                           "Units_in_utt<=1",
                                           "Bouts_in_utt==1",
                                           "Bouts_in_utt<=0",
                                           "In_pause"}));
}

TEST(LaughterQuestions, RejectsBadInput) {
  EXPECT_THROW(laughter_questions({{"not a label"}}), Error);
  const std::vector<std::vector<std::string>> names = {{"x^x-a+x=x@1_1/A:1_1/B:1_1&1/C:1_1"}};
  EXPECT_NO_THROW(laughter_questions(names, {{"V", {"a", "e"}}}));
  EXPECT_THROW(laughter_questions(names, {{"V", {}}}), Error);
  EXPECT_THROW(laughter_questions(names, {{"V", {"a", "a"}}}), Error);
  EXPECT_THROW(laughter_questions(names, {{"V", {"a+"}}}), Error);
  EXPECT_THROW(laughter_questions(names, {{"a", {"e"}}}), Error);  // C-a twice
  EXPECT_THROW(laughter_questions(names, {{"x", {"e"}}}), Error);  // L-x twice
  EXPECT_THROW(laughter_questions(names, {{"V w", {"e"}}}), Error);
}

}  // namespace
}  // namespace lasyn
