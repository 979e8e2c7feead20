#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "analysis/rating_model.hpp"

namespace lasyn {

// --effects and the standard deviations of the rating model (analysis/rating_model.hpp), which
// `lasyn study simulate` and `lasyn study power` share.
struct RatingModelFlags {
  std::string effects = format_rating_effects(default_rating_effects());
  RatingModel model;
};

void add_rating_model_flags(CLI::App& command, RatingModelFlags& flags);

// The model the flags give; Error naming the option that is wrong.
RatingModel rating_model_of(const RatingModelFlags& flags);

}  // namespace lasyn
