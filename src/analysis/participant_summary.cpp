#include "analysis/participant_summary.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/text_lines.hpp"

namespace lasyn {

namespace {

constexpr const char* kSimulatedAgent = "lasyn-simulated";

std::string number_in_words(int n) {
  static const char* const ones[] = {"zero",    "one",     "two",       "three",    "four",
                                     "five",    "six",     "seven",     "eight",    "nine",
                                     "ten",     "eleven",  "twelve",    "thirteen", "fourteen",
                                     "fifteen", "sixteen", "seventeen", "eighteen", "nineteen"};
  static const char* const tens[] = {"",      "",      "twenty",  "thirty", "forty",
                                     "fifty", "sixty", "seventy", "eighty", "ninety"};
  if (n < 0 || n >= 100) return std::to_string(n);
  if (n < 20) return ones[n];
  return n % 10 ? fmt::format("{}-{}", tens[n / 10], ones[n % 10]) : tens[n / 10];
}

void add_answers(ParticipantSummary& s, const ParticipantRecord& p, double& age_sum) {
  ++s.with_answers;
  if (p.user_agent.rfind(kSimulatedAgent, 0) == 0) ++s.simulated;
  const auto answer = [&p](const char* field) -> const std::string* {
    const auto it = p.answers.find(field);
    return it == p.answers.end() ? nullptr : &it->second;
  };
  if (const auto* g = answer("pre_gender")) ++s.gender[*g];
  if (const auto* l = answer("pre_listening")) ++s.listening[*l];
  for (const char* field : {"pre_audio_expert", "pre_image_expert", "pre_laughter_research"})
    if (const auto* a = answer(field); a && *a == "yes") ++s.yes[field + 4];
  const auto* age_text = answer("pre_age");
  const auto age = age_text ? parse_finite_double(*age_text) : std::nullopt;
  if (!age) return;
  ++s.ages;
  age_sum += *age;
  s.age_min = std::min(s.age_min.value_or(*age), *age);
  s.age_max = std::max(s.age_max.value_or(*age), *age);
}

}  // namespace

ParticipantSummary summarize_participants(
    const std::set<std::string>& analysed,
    const std::optional<std::vector<ParticipantRecord>>& participants) {
  ParticipantSummary s;
  s.participants = int(analysed.size());
  if (!participants) return s;
  double age_sum = 0;
  for (const auto& p : *participants)
    if (analysed.count(p.participant)) add_answers(s, p, age_sum);
  if (s.ages) s.age_mean = age_sum / s.ages;
  return s;
}

std::string participant_sentence(const ParticipantSummary& s) {
  std::string words = number_in_words(s.participants);
  words[0] = char(std::toupper(static_cast<unsigned char>(words[0])));
  std::string text = fmt::format("{} participant{}", words, s.participants == 1 ? "" : "s");
  std::vector<std::string> parts;
  // Most frequent first, as "33 male, 13 female".
  std::vector<std::pair<std::string, int>> genders(s.gender.begin(), s.gender.end());
  std::stable_sort(genders.begin(), genders.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  for (const auto& [gender, count] : genders) parts.push_back(fmt::format("{} {}", count, gender));
  std::string inside = fmt::format("{}", fmt::join(parts, ", "));
  if (s.age_mean)
    inside += fmt::format("{}aged {:g} to {:g} with mean age {:.1f}", inside.empty() ? "" : ", ",
                          *s.age_min, *s.age_max, *s.age_mean);
  if (!inside.empty()) text += " (" + inside + ")";
  return text;
}

}  // namespace lasyn
