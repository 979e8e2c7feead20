#include "analysis/rating_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/error.hpp"

namespace lasyn {
namespace {

// What an error message may echo of the user's text: one short line of printable ASCII.
std::string quoted(std::string_view text) {
  std::string shown;
  for (const char c : text.substr(0, 40)) shown += c >= 32 && c < 127 ? c : '?';
  return "\"" + shown + (text.size() > 40 ? "...\"" : "\"");
}

[[noreturn]] void refuse(std::string_view item, const std::string& problem) {
  throw Error(fmt::format("--effects: {}: {} (expected e.g. C1=2.9,C2=1.6,C3=2.4,C4=1.2)",
                          quoted(item), problem));
}

bool is_condition_name(std::string_view name) {
  return !name.empty() && name.size() <= 32 && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

double effect_value(std::string_view item, std::string_view text) {
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() ||
      !std::isfinite(value))
    refuse(item, "the effect is not a finite number");
  return value;
}

void check_sd(double sd, const char* option) {
  if (!std::isfinite(sd) || sd < 0)
    throw Error(fmt::format("{} {}: expected a finite standard deviation >= 0", option, sd));
}

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// The streams of a rater's generator: one per kind of draw.
enum Stream : std::uint64_t { kParticipants = 1, kVideos = 2, kNoise = 3 };

}  // namespace

RatingEffects default_rating_effects() {
  return {{"C1", 2.9}, {"C2", 1.6}, {"C3", 2.4}, {"C4", 1.2}};
}

RatingEffects parse_rating_effects(std::string_view text) {
  RatingEffects effects;
  if (text.empty()) refuse(text, "no effects given");
  for (std::size_t from = 0; from <= text.size();) {
    const std::size_t comma = std::min(text.find(',', from), text.size());
    const std::string_view item = text.substr(from, comma - from);
    const std::size_t equals = item.find('=');
    if (equals == std::string_view::npos) refuse(item, "expected CONDITION=EFFECT");
    const std::string_view name = item.substr(0, equals);
    if (!is_condition_name(name))
      refuse(item, "a condition's name is 1 to 32 letters, digits or '_'");
    if (!effects.emplace(std::string(name), effect_value(item, item.substr(equals + 1))).second)
      refuse(item, "the condition is given twice");
    from = comma + 1;
  }
  return effects;
}

std::string format_rating_effects(const RatingEffects& effects) {
  std::string text;
  for (const auto& [name, effect] : effects)
    text += fmt::format("{}{}={}", text.empty() ? "" : ",", name, effect);
  return text;
}

void check_effects_match(const RatingEffects& effects, const std::set<std::string>& conditions,
                         const std::string& where) {
  for (const std::string& c : conditions)
    if (!effects.count(c))
      throw Error(fmt::format("--effects {}: no effect for condition {} of {}",
                              format_rating_effects(effects), c, where));
  for (const auto& [c, effect] : effects)
    if (!conditions.count(c))
      throw Error(fmt::format("--effects {}: {} has no videos of condition {}",
                              format_rating_effects(effects), where, c));
}

void check_rating_model(const RatingModel& model) {
  check_sd(model.participant_sd, "--participant-sd");
  check_sd(model.video_sd, "--video-sd");
  check_sd(model.noise_sd, "--noise-sd");
  check_sd(model.question_sd, "--question-sd");
  if (model.question_sd > model.noise_sd)
    throw Error(
        fmt::format("--question-sd {}: is part of the rating noise, so at most --noise-sd {}",
                    model.question_sd, model.noise_sd));
}

double expected_score(double effect, const RatingModel& model, const RatingQuestion& question) {
  const double sd = std::hypot(model.participant_sd, model.video_sd, model.noise_sd);
  // P(score <= k) for the rounded latent score, a step function when there is no spread.
  const auto at_most = [&](int k) {
    const double edge = k + 0.5 - effect;
    return sd > 0 ? normal_cdf(edge / sd) : edge > 0 ? 1.0 : 0.0;
  };
  double mean = question.max;
  for (int k = question.min; k < question.max; ++k) mean -= at_most(k);
  return mean;
}

SyntheticRater::SyntheticRater(RatingModel model, const Rng& rng)
    : model_(std::move(model)),
      participants_(rng.fork(kParticipants)),
      videos_(rng.fork(kVideos)),
      noise_(rng.fork(kNoise)) {
  check_rating_model(model_);
}

double SyntheticRater::effect(const std::string& condition) const {
  const auto it = model_.effects.find(condition);
  if (it == model_.effects.end())
    throw Error(fmt::format("--effects: no effect for condition {}", condition));
  return it->second;
}

std::vector<int> SyntheticRater::scores(std::uint64_t participant, std::uint64_t video,
                                        double effect,
                                        const std::vector<RatingQuestion>& questions) const {
  const double bias = model_.participant_sd * participants_.fork(participant).normal();
  const double own = model_.video_sd * videos_.fork(video).normal();
  Rng noise = noise_.fork(participant).fork(video);
  const double shared_sd =
      std::sqrt(model_.noise_sd * model_.noise_sd - model_.question_sd * model_.question_sd);
  const double latent = effect + bias + own + shared_sd * noise.normal();
  std::vector<int> scores;
  scores.reserve(questions.size());
  for (const RatingQuestion& q : questions) {
    const double rounded = std::round(latent + model_.question_sd * noise.normal());
    scores.push_back(static_cast<int>(std::clamp(rounded, double(q.min), double(q.max))));
  }
  return scores;
}

}  // namespace lasyn
