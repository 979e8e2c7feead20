#pragma once

// Who took part, as a paper reports it: "Forty-six participants (33 male, 13 female, aged 15
// to 49 with mean age 26.5)", from the pre-questionnaire's answers (the default design's
// fields: age, gender, audio_expert, image_expert, laughter_research, listening).
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "analysis/rating_table.hpp"

namespace lasyn {

struct ParticipantSummary {
  int participants = 0;               // who gave the analysed ratings
  int with_answers = 0;               // of them, how many appear in participants.csv
  int simulated = 0;                  // made by `lasyn study simulate`
  std::map<std::string, int> gender;  // answer -> count
  std::optional<double> age_min, age_max, age_mean;
  int ages = 0;
  // Yes-answers of the yes/no questions, and the listening answers, by field.
  std::map<std::string, int> yes, listening;
};

ParticipantSummary summarize_participants(
    const std::set<std::string>& analysed,
    const std::optional<std::vector<ParticipantRecord>>& participants);

// The paper's sentence, the count spelled out in words when below a hundred.
std::string participant_sentence(const ParticipantSummary& summary);

}  // namespace lasyn
