#pragma once

// Figure 5 of the paper as SVG: for each condition a group of bars, one per question, each the
// mean score with its standard error as an error bar; the scale's labels on the vertical axis.
#include <string>

#include "analysis/study_analysis.hpp"

namespace lasyn {

// `note` (e.g. "simulated raters") is printed under the title when not empty.
std::string figure5_svg(const StudyAnalysis& analysis, const std::string& note);

}  // namespace lasyn
