#pragma once

// The synthetic rater of `lasyn study simulate` and `lasyn study power`: the score participant
// p gives video v of condition c on question q is
//
//   round(effect_c + b_p + u_v + e_pv + e_pvq), clipped to q's scale,
//
// with b_p ~ N(0, participant_sd^2) a participant's bias, u_v ~ N(0, video_sd^2) a video's
// own effect, and rating noise of sd noise_sd split into a part shared by the questions of one
// rating, e_pv ~ N(0, noise_sd^2 - question_sd^2), and a part of each question's own,
// e_pvq ~ N(0, question_sd^2). The shared part is what makes the three questions correlate as
// the paper reports (0.80-0.89); with the defaults they do at about 0.85.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/rng.hpp"
#include "study/study_design.hpp"

namespace lasyn {

// Condition name -> its mean on the scale, before rounding and clipping.
using RatingEffects = std::map<std::string, double>;

// The condition means read, approximately, from the paper's Figure 5 (0-4 scale): the
// original sound far above the synthesized one, C1 > C3 > C2 > C4.
RatingEffects default_rating_effects();

struct RatingModel {
  RatingEffects effects = default_rating_effects();
  double participant_sd = 0.5, video_sd = 0.4, noise_sd = 0.8, question_sd = 0.4;
};

// "C1=2.9,C2=1.6,C3=2.4,C4=1.2": names of letters, digits and '_', finite numbers, each
// condition once. Throws Error, one line beginning "--effects:", for anything else.
RatingEffects parse_rating_effects(std::string_view text);
std::string format_rating_effects(const RatingEffects& effects);

// Throws Error, naming `where` (the study or the stimuli), unless `effects` gives each of
// `conditions` an effect and no other condition one.
void check_effects_match(const RatingEffects& effects, const std::set<std::string>& conditions,
                         const std::string& where);

// Throws Error naming the option (--participant-sd, ...) of a negative or non-finite sd, or a
// question_sd above noise_sd.
void check_rating_model(const RatingModel& model);

// The mean score the model gives a condition of mean `effect` on `question`, over participants
// and videos: what rounding and clipping make of it (below the effect near the top of the
// scale, above it near the bottom).
double expected_score(double effect, const RatingModel& model, const RatingQuestion& question);

class SyntheticRater {
 public:
  // Every draw comes from `rng`'s forks, by participant and video, so that a score depends
  // only on the generator's seed and the (participant, video) pair, never on the order.
  // Throws as check_rating_model does.
  SyntheticRater(RatingModel model, const Rng& rng);

  // The effect of `condition`; Error when the model has none.
  double effect(const std::string& condition) const;

  // The scores of participant `participant`'s rating of video `video`, whose condition's
  // effect is `effect`: one per question, in the order of `questions`.
  std::vector<int> scores(std::uint64_t participant, std::uint64_t video, double effect,
                          const std::vector<RatingQuestion>& questions) const;

 private:
  RatingModel model_;
  Rng participants_, videos_, noise_;
};

}  // namespace lasyn
