#include "formats/question_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <optional>
#include <set>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/text_lines.hpp"
#include "formats/laughter_context.hpp"

namespace lasyn {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
bool is_control(char c) {
  const auto byte = static_cast<unsigned char>(c);
  return byte <= ' ' || byte == 0x7f;  // space counts: neither names nor patterns hold one
}

std::string name_problem(std::string_view name) {
  if (name.empty()) return "question name is empty";
  for (char c : name) {
    if (is_control(c))
      return "question name " + quoted_token(name) + " holds whitespace or a control character";
    if (c == '"') return "question name " + quoted_token(name) + " holds a '\"'";
  }
  return {};
}

std::string pattern_problem(std::string_view pattern) {
  if (pattern.empty()) return "empty pattern";
  for (char c : pattern) {
    if (is_control(c))
      return "pattern " + quoted_token(pattern) + " holds whitespace or a control character";
    if (c == ',' || c == '{' || c == '}' || c == '"') {
      return "pattern " + quoted_token(pattern) + " holds a '" + std::string(1, c) + "'";
    }
  }
  return {};
}

// Reads one `QS "NAME" {P, P}` line; `rest` is the line after its leading blanks.
class QuestionLine {
 public:
  QuestionLine(std::string_view rest, const TextLines& lines) : rest_(rest), lines_(lines) {}

  HtsQuestion parse() {
    if (rest_.substr(0, 2) != "QS")
      throw lines_.error("expected a question 'QS \"NAME\" {PATTERN,...}'");
    rest_.remove_prefix(2);
    skip_blanks();
    HtsQuestion question;
    question.name = name();
    skip_blanks();
    expect('{', "after the question name");
    while (true) {
      skip_blanks();
      question.patterns.push_back(pattern());
      skip_blanks();
      if (!rest_.empty() && rest_[0] == ',') {
        rest_.remove_prefix(1);
        continue;
      }
      expect('}', "or ',' after pattern " + quoted_token(question.patterns.back()));
      break;
    }
    skip_blanks();
    if (!rest_.empty()) throw lines_.error("unexpected " + quoted_token(rest_) + " after '}'");
    return question;
  }

 private:
  void skip_blanks() {
    while (!rest_.empty() && is_blank(rest_[0])) rest_.remove_prefix(1);
  }

  void expect(char c, const std::string& where) {
    if (rest_.empty() || rest_[0] != c) {
      throw lines_.error("expected '" + std::string(1, c) + "' " + where);
    }
    rest_.remove_prefix(1);
  }

  std::string name() {
    expect('"', "before the question name (QS \"NAME\" {...})");
    const std::size_t close = rest_.find('"');
    if (close == std::string_view::npos) throw lines_.error("question name has no closing '\"'");
    const std::string_view name = rest_.substr(0, close);
    const std::string problem = name_problem(name);
    if (!problem.empty()) throw lines_.error(problem);
    rest_.remove_prefix(close + 1);
    return std::string(name);
  }

  std::string pattern() {
    std::size_t end = 0;
    while (end < rest_.size() && !is_blank(rest_[end]) && rest_[end] != ',' && rest_[end] != '}') {
      ++end;
    }
    const std::string_view pattern = rest_.substr(0, end);
    const std::string problem = pattern_problem(pattern);
    if (!problem.empty()) throw lines_.error(problem);
    rest_.remove_prefix(end);
    return std::string(pattern);
  }

  std::string_view rest_;
  const TextLines& lines_;
};

// The five unit positions of a full-context name, each as the text around the unit.
struct UnitSlot {
  const char* name;
  const char* before;
  const char* after;
};
constexpr std::array<UnitSlot, 5> kUnitSlots = {{{"LL", "", "^*"},
                                                 {"L", "*^", "-*"},
                                                 {"C", "*-", "+*"},
                                                 {"R", "*+", "=*"},
                                                 {"RR", "*=", "@*"}}};

// A count field: its question name, the text around its value in a pattern (one side of which
// occurs once per name, which makes the pattern exact) and how it is read.
struct CountSlot {
  const char* name;
  const char* before;
  const char* after;
  int least;
  std::optional<int> (*get)(const FullContext&);
};
template <int BoutPlace::*field>
std::optional<int> bout_field(const FullContext& c) {
  return c.bout ? std::optional<int>((*c.bout).*field) : std::nullopt;
}
constexpr std::array<CountSlot, 9> kCountSlots = {{
    {"Pos_in_bout_fw", "*@", "_*", 1, bout_field<&BoutPlace::position_fw>},
    {"Pos_in_bout_bw", "*_", "/A:*", 1, bout_field<&BoutPlace::position_bw>},
    {"Pos_in_utt_fw", "*/A:", "_*", 1,
     [](const FullContext& c) -> std::optional<int> { return c.utterance_fw; }},
    {"Pos_in_utt_bw", "*_", "/B:*", 1,
     [](const FullContext& c) -> std::optional<int> { return c.utterance_bw; }},
    {"Bout_in_utt_fw", "*/B:", "_*", 1, bout_field<&BoutPlace::bout_fw>},
    {"Bout_in_utt_bw", "*_", "&*", 1, bout_field<&BoutPlace::bout_bw>},
    {"Units_in_bout", "*&", "/C:*", 1, bout_field<&BoutPlace::bout_units>},
    {"Units_in_utt", "*/C:", "_*", 1,
     [](const FullContext& c) -> std::optional<int> { return c.utterance_units; }},
    {"Bouts_in_utt", "*_", "", 0,
     [](const FullContext& c) -> std::optional<int> { return c.utterance_bouts; }},
}};
// "<=" questions stop here: past it, counts are rare and their order matters little.
constexpr int kMaxCeiling = 20;

// What the training names hold, per field.
struct SeenContexts {
  std::set<std::string> units;
  std::array<bool, 5> none{};  // "x" seen in a unit slot
  std::array<std::set<int>, kCountSlots.size()> counts;
  bool pause = false;
};

SeenContexts collect_contexts(const std::vector<std::vector<std::string>>& utterances) {
  SeenContexts seen;
  for (const auto& names : utterances) {
    for (const std::string& name : names) {
      const FullContext c = parse_full_context(name);
      for (std::size_t k = 0; k < kUnitSlots.size(); ++k) {
        if (c.units[k] == "x") {
          seen.none[k] = true;
        } else {
          seen.units.insert(c.units[k]);
        }
      }
      for (std::size_t k = 0; k < kCountSlots.size(); ++k) {
        if (const auto value = kCountSlots[k].get(c)) seen.counts[k].insert(*value);
      }
      seen.pause = seen.pause || !c.bout;
    }
  }
  return seen;
}

void check_groups(const std::map<std::string, std::vector<std::string>>& groups,
                  const std::set<std::string>& units) {
  for (const auto& [group, members] : groups) {
    std::string problem = unit_name_problem(group);
    if (!problem.empty()) throw Error("unit group " + quoted_token(group) + ": name " + problem);
    if (units.count(group)) {
      throw Error("unit group " + quoted_token(group) +
                  " is named like a unit, so their questions clash");
    }
    if (members.empty()) throw Error("unit group " + quoted_token(group) + " has no member");
    std::set<std::string_view> distinct;
    for (const std::string& member : members) {
      problem = unit_name_problem(member);
      if (!problem.empty())
        throw Error("unit group " + quoted_token(group) + ": member " + quoted_token(member) + " " +
                    problem);
      if (!distinct.insert(member).second) {
        throw Error("unit group " + quoted_token(group) + " lists " + quoted_token(member) +
                    " twice");
      }
    }
  }
}

void add_unit_questions(const SeenContexts& seen,
                        const std::map<std::string, std::vector<std::string>>& groups,
                        std::vector<HtsQuestion>& questions) {
  for (std::size_t k = 0; k < kUnitSlots.size(); ++k) {
    const UnitSlot& slot = kUnitSlots[k];
    const auto pattern = [&](const std::string& unit) { return slot.before + unit + slot.after; };
    for (const std::string& unit : seen.units) {
      questions.push_back({std::string(slot.name) + "-" + unit, {pattern(unit)}});
    }
    if (seen.none[k]) questions.push_back({std::string(slot.name) + "-x", {pattern("x")}});
  }
  for (const UnitSlot& slot : kUnitSlots) {
    for (const auto& [group, members] : groups) {
      HtsQuestion question{std::string(slot.name) + "-" + group, {}};
      for (const std::string& unit : members)
        question.patterns.push_back(slot.before + unit + slot.after);
      questions.push_back(std::move(question));
    }
  }
}

void add_count_questions(const SeenContexts& seen, std::vector<HtsQuestion>& questions) {
  for (std::size_t k = 0; k < kCountSlots.size(); ++k) {
    const CountSlot& slot = kCountSlots[k];
    const auto pattern = [&](int value) {
      return fmt::format("{}{}{}", slot.before, value, slot.after);
    };
    const std::set<int>& values = seen.counts[k];
    for (int value : values) {
      questions.push_back({fmt::format("{}=={}", slot.name, value), {pattern(value)}});
    }
    if (values.empty()) continue;
    const int ceiling = std::min(*values.rbegin() - 1, kMaxCeiling);
    HtsQuestion question;
    for (int value = slot.least; value <= ceiling; ++value) {
      question.name = fmt::format("{}<={}", slot.name, value);
      question.patterns.push_back(pattern(value));
      questions.push_back(question);
    }
  }
}
}  // namespace

std::vector<HtsQuestion> parse_question_file(std::string_view text, const std::string& file) {
  TextLines lines(text, file);
  std::vector<HtsQuestion> questions;
  std::map<std::string, std::size_t, std::less<>> first_line;
  while (const auto line = lines.next()) {
    std::string_view rest = *line;
    while (!rest.empty() && is_blank(rest[0])) rest.remove_prefix(1);
    if (rest.empty() || rest[0] == '#') continue;
    HtsQuestion question = QuestionLine(rest, lines).parse();
    const auto [it, inserted] = first_line.emplace(question.name, lines.line_number());
    if (!inserted) {
      throw lines.error(fmt::format("question {} is already defined on line {}",
                                    quoted_token(question.name), it->second));
    }
    questions.push_back(std::move(question));
  }
  return questions;
}

std::vector<HtsQuestion> read_question_file(const std::filesystem::path& path) {
  return parse_question_file(read_file(path), path.string());
}

std::string format_question_file(const std::vector<HtsQuestion>& questions) {
  std::set<std::string_view> names;
  std::string text;
  for (const HtsQuestion& q : questions) {
    std::string problem = name_problem(q.name);
    if (problem.empty() && q.patterns.empty())
      problem = "question " + quoted_token(q.name) + " has no pattern";
    for (const std::string& p : q.patterns) {
      if (problem.empty()) problem = pattern_problem(p);
    }
    if (problem.empty() && !names.insert(q.name).second) {
      problem = "question " + quoted_token(q.name) + " is defined twice";
    }
    if (!problem.empty()) throw Error("cannot write question file: " + problem);
    text += "QS \"" + q.name + "\" {";
    for (std::size_t i = 0; i < q.patterns.size(); ++i) {
      if (i > 0) text += ',';
      text += q.patterns[i];
    }
    text += "}\n";
  }
  return text;
}

void write_question_file(const std::filesystem::path& path,
                         const std::vector<HtsQuestion>& questions) {
  write_file(path, format_question_file(questions));
}

std::vector<HtsQuestion> laughter_questions(
    const std::vector<std::vector<std::string>>& utterance_full_context_names,
    const std::map<std::string, std::vector<std::string>>& unit_groups) {
  const SeenContexts seen = collect_contexts(utterance_full_context_names);
  check_groups(unit_groups, seen.units);
  std::vector<HtsQuestion> questions;
  add_unit_questions(seen, unit_groups, questions);
  add_count_questions(seen, questions);
  if (seen.pause) questions.push_back({"In_pause", {"*@x_*"}});
  return questions;
}

}  // namespace lasyn
