#include "cli/rating_model_flags.hpp"

namespace lasyn {

void add_rating_model_flags(CLI::App& command, RatingModelFlags& flags) {
  command
      .add_option("--effects", flags.effects,
                  "Each condition's mean score before rounding (default: read approximately "
                  "from the paper's Figure 5)")
      ->capture_default_str();
  command.add_option("--participant-sd", flags.model.participant_sd, "SD of a participant's bias")
      ->capture_default_str();
  command.add_option("--video-sd", flags.model.video_sd, "SD of a video's own effect")
      ->capture_default_str();
  command
      .add_option("--noise-sd", flags.model.noise_sd, "SD of a rating's noise, on each question")
      ->capture_default_str();
  command
      .add_option("--question-sd", flags.model.question_sd,
                  "The part of --noise-sd of each question's own (the rest is shared by a "
                  "rating's questions, which makes them correlate)")
      ->capture_default_str();
}

RatingModel rating_model_of(const RatingModelFlags& flags) {
  RatingModel model = flags.model;
  model.effects = parse_rating_effects(flags.effects);
  check_rating_model(model);
  return model;
}

}  // namespace lasyn
