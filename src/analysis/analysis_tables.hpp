#pragma once

// The analysis as CSV files for R and pandas, one table each (src/analysis/README.md lists
// their columns). Numbers are written in full (the shortest text that reads back to the same
// double); an undefined value is "nan".
#include <map>
#include <string>

#include "analysis/study_analysis.hpp"

namespace lasyn {

// File name -> content: participant-summary.csv, screening.csv, means.csv, correlations.csv,
// anova.csv, pairs.csv, mixed-model.csv.
std::map<std::string, std::string> analysis_tables(const StudyAnalysis& analysis);

}  // namespace lasyn
