#include "analysis/rating_table.hpp"

#include <sstream>

#include "core/csv_table.hpp"
#include "core/files.hpp"
#include "core/text_lines.hpp"

namespace lasyn {

namespace {

const std::string* optional_field(const CsvTable& table, std::size_t row,
                                  std::optional<std::size_t> column) {
  if (!column || table.at(row, *column).empty()) return nullptr;
  return &table.at(row, *column);
}

double number_at(const CsvTable& table, std::size_t row, std::size_t column) {
  const std::string& text = table.at(row, column);
  if (auto value = parse_finite_double(text)) return *value;
  throw table.error(row, table.columns()[column] + " " + quoted_token(text) + " is not a number");
}

std::optional<bool> flag_at(const CsvTable& table, std::size_t row,
                            std::optional<std::size_t> column) {
  const std::string* text = optional_field(table, row, column);
  if (!text) return std::nullopt;
  if (*text == "true" || *text == "1") return true;
  if (*text == "false" || *text == "0") return false;
  throw table.error(row, "ended " + quoted_token(*text) + " is neither true nor false");
}

std::string required_text(const CsvTable& table, std::size_t row, std::size_t column) {
  const std::string& text = table.at(row, column);
  if (text.empty()) throw table.error(row, "empty " + table.columns()[column]);
  return text;
}

std::vector<std::string> split_commas(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  for (std::string part; std::getline(stream, part, ',');)
    if (!part.empty()) parts.push_back(part);
  return parts;
}

}  // namespace

std::vector<Rating> parse_ratings_csv(std::string_view text, const std::string& file) {
  const CsvTable table(text, file);
  const std::size_t participant = table.require("participant"), video = table.require("video"),
                    condition = table.require("condition"), question = table.require("question"),
                    score = table.require("score");
  const auto utterance = table.find("utterance"), kind = table.find("kind"),
             seconds = table.find("seconds_to_rate"), ended = table.find("ended");
  std::vector<Rating> ratings;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    Rating r;
    const auto* k = optional_field(table, row, kind);
    r.kind = k ? *k : "test";
    r.participant = required_text(table, row, participant);
    r.video = required_text(table, row, video);
    // The trapping video belongs to no condition.
    r.condition =
        r.kind == "test" ? required_text(table, row, condition) : table.at(row, condition);
    r.question = required_text(table, row, question);
    r.score = number_at(table, row, score);
    if (const auto* u = optional_field(table, row, utterance)) r.utterance = *u;
    if (optional_field(table, row, seconds)) r.seconds_to_rate = number_at(table, row, *seconds);
    r.ended = flag_at(table, row, ended);
    ratings.push_back(std::move(r));
  }
  return ratings;
}

std::vector<ParticipantRecord> parse_participants_csv(std::string_view text,
                                                      const std::string& file) {
  const CsvTable table(text, file);
  const std::size_t participant = table.require("participant");
  const auto status = table.find("status"), user_agent = table.find("user_agent"),
             failures = table.find("quality_failures");
  std::vector<ParticipantRecord> records;
  for (std::size_t row = 0; row < table.rows(); ++row) {
    ParticipantRecord p;
    p.participant = required_text(table, row, participant);
    if (const auto* s = optional_field(table, row, status)) p.status = *s;
    if (const auto* u = optional_field(table, row, user_agent)) p.user_agent = *u;
    if (const auto* f = optional_field(table, row, failures)) p.quality_failures = split_commas(*f);
    for (std::size_t c = 0; c < table.columns().size(); ++c) {
      const std::string& name = table.columns()[c];
      const bool answer = name.rfind("pre_", 0) == 0 || name.rfind("post_", 0) == 0;
      if (answer && !table.at(row, c).empty()) p.answers[name] = table.at(row, c);
    }
    records.push_back(std::move(p));
  }
  return records;
}

std::vector<Rating> read_ratings_csv(const std::filesystem::path& file) {
  return parse_ratings_csv(read_file(file), file.string());
}

std::vector<ParticipantRecord> read_participants_csv(const std::filesystem::path& file) {
  return parse_participants_csv(read_file(file), file.string());
}

}  // namespace lasyn
