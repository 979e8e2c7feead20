#pragma once

// What the analysis reads: the long-format ratings of `lasyn study export` (or of any test
// that writes the same columns) and, optionally, its participants.csv. Only the columns the
// analysis needs are required; the others are used when present.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lasyn {

struct Rating {
  std::string participant, video, condition, question;
  std::string utterance;  // "" when the file has no utterance column
  std::string kind;       // "test", "gold" or "trapping"; "test" when there is no column
  double score = 0;
  std::optional<double> seconds_to_rate;  // from the video's end to the rating
  std::optional<bool> ended;              // whether the video was played to its end
};

struct ParticipantRecord {
  std::string participant, status, user_agent;
  std::vector<std::string> quality_failures;   // "trapping", "gold", "straightlining"
  std::map<std::string, std::string> answers;  // questionnaire answers by column: "pre_age"
};

// Required columns: participant, video, condition, question, score (a finite number).
// Throws Error naming the file and line of the first bad record.
std::vector<Rating> read_ratings_csv(const std::filesystem::path& file);
// Required column: participant.
std::vector<ParticipantRecord> read_participants_csv(const std::filesystem::path& file);

// The same from text, for the fuzz targets; `file` names it in errors.
std::vector<Rating> parse_ratings_csv(std::string_view text, const std::string& file);
std::vector<ParticipantRecord> parse_participants_csv(std::string_view text,
                                                      const std::string& file);

}  // namespace lasyn
