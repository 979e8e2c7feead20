#pragma once

// lasyn study simulate: synthetic participants who take a study as real ones do, one after
// another, each request the participant's page would send (start with consent, the
// pre-questionnaire, the instructions, every video's play and end events and its rating, the
// post-questionnaire), either to the study's store in this process or over HTTP to a running
// `lasyn study serve`. They rate the test and training videos with the rating model
// (rating_model.hpp), the trapping and gold videos as the design asks, and so pass its quality
// checks. They come with the user agent kSimulatedUserAgent, which reports can tell apart.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "analysis/rating_model.hpp"

namespace lasyn {

inline constexpr const char* kSimulatedUserAgent = "lasyn-simulated/1";

struct StudySimulationOptions {
  // The study; read for its design and for which video is which even when the participants
  // go over HTTP, since the server never says.
  std::filesystem::path study;
  int participants = 0;
  RatingModel model;
  // The draws of the ratings and answers; the videos are drawn by the study, from its own.
  // A second simulation on the same study needs another seed, or repeats the first's raters.
  std::uint64_t seed = 1;
  std::string url;  // "http://127.0.0.1:8080": through that server; empty: in process
};

struct StudySimulationResult {
  int participants = 0;
  std::size_t ratings = 0;  // of test videos, one per video and participant
  // Per condition, the mean score the model expects on the design's first question.
  RatingEffects expected_means;
};

// Throws Error naming the option (--participants, --effects, --url) before any participant
// starts when the options do not fit the study, and naming the participant and the request
// when the study refuses one.
StudySimulationResult simulate_study(const StudySimulationOptions& options);

std::string format_study_simulation_summary(const StudySimulationOptions& options,
                                            const StudySimulationResult& result);

}  // namespace lasyn
