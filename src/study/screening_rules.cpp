#include "study/screening_rules.hpp"

#include <fmt/format.h>

#include <vector>

#include "core/error.hpp"
#include "core/text_lines.hpp"

namespace lasyn {

namespace {

double threshold(std::string_view rule, std::string_view value) {
  const auto number = parse_finite_double(value);
  if (value.empty() || !number || *number < 0)
    throw Error(fmt::format("rule '{}' needs a threshold of 0 or more, as {}=VALUE", rule, rule));
  return *number;
}

void no_threshold(std::string_view rule, std::string_view value, bool has_value) {
  if (has_value || !value.empty()) throw Error(fmt::format("rule '{}' takes no threshold", rule));
}

void add_rule(ScreeningRules& rules, std::string_view item) {
  const auto equals = item.find('=');
  const std::string_view rule = item.substr(0, equals);
  const bool has_value = equals != std::string_view::npos;
  const std::string_view value = has_value ? item.substr(equals + 1) : std::string_view();
  if (rule == "trapping" || rule == "gold" || rule == "not-ended") {
    no_threshold(rule, value, has_value);
    (rule == "trapping" ? rules.trapping : rule == "gold" ? rules.gold : rules.not_ended) = true;
  } else if (rule == "fast") {
    rules.fast = threshold(rule, value);
  } else if (rule == "straightlining") {
    rules.straightlining = threshold(rule, value);
  } else if (rule == "video-correlation") {
    rules.video_correlation = threshold(rule, value);
  } else if (rule == "condition-correlation") {
    rules.condition_correlation = threshold(rule, value);
  } else {
    throw Error(
        fmt::format("unknown rule {} (known: trapping, gold, not-ended, fast=S, "
                    "straightlining=V, video-correlation=R, condition-correlation=R)",
                    quoted_token(rule)));
  }
}

}  // namespace

ScreeningRules parse_screening_rules(std::string_view text) {
  ScreeningRules rules;
  while (!text.empty()) {
    const auto comma = text.find(',');
    const std::string_view item = text.substr(0, comma);
    if (item.empty()) throw Error("an empty rule in the list");
    add_rule(rules, item);
    if (comma == std::string_view::npos) break;
    text.remove_prefix(comma + 1);
    if (text.empty()) throw Error("an empty rule at the end of the list");
  }
  return rules;
}

std::string format_screening_rules(const ScreeningRules& rules) {
  std::vector<std::string> items;
  if (rules.trapping) items.push_back("trapping");
  if (rules.gold) items.push_back("gold");
  if (rules.not_ended) items.push_back("not-ended");
  const auto with = [&items](const char* rule, const std::optional<double>& value) {
    if (value) items.push_back(fmt::format("{}={}", rule, *value));
  };
  with("fast", rules.fast);
  with("straightlining", rules.straightlining);
  with("video-correlation", rules.video_correlation);
  with("condition-correlation", rules.condition_correlation);
  return fmt::format("{}", fmt::join(items, ","));
}

}  // namespace lasyn
