#include "tests/support/pitch_score.hpp"

#include <algorithm>
#include <cmath>

namespace lasyn::testing_support {
namespace {

double ratio(std::size_t part, std::size_t whole, double if_none) {
  return whole ? static_cast<double>(part) / static_cast<double>(whole) : if_none;
}

}  // namespace

void PitchScore::add(const std::vector<double>& estimate, const std::vector<double>& reference) {
  const std::size_t n = std::min(estimate.size(), reference.size());
  for (std::size_t i = 0; i < n; ++i) count(estimate[i], reference[i]);
}

void PitchScore::count(double estimate, double reference) {
  ++frames;
  const bool voiced = estimate > 0, reference_voiced = reference > 0;
  voicing_agree += voiced == reference_voiced;
  if (!voiced || !reference_voiced) return;
  ++both_voiced;
  if (std::abs(estimate - reference) > 0.2 * reference) {
    ++gross_errors;
    return;
  }
  const double c = 1200 * std::log2(estimate / reference);
  cents += c;
  absolute_cents += std::abs(c);
  squared_cents += c * c;
}

void PitchScore::add(const PitchScore& other) {
  frames += other.frames;
  both_voiced += other.both_voiced;
  gross_errors += other.gross_errors;
  voicing_agree += other.voicing_agree;
  cents += other.cents;
  absolute_cents += other.absolute_cents;
  squared_cents += other.squared_cents;
}

// With nothing to compare, the rates read as failures: every gross error, no agreement, and
// fine errors that no bound accepts.
double PitchScore::gross_error_rate() const { return ratio(gross_errors, both_voiced, 1.0); }
double PitchScore::voicing_agreement() const { return ratio(voicing_agree, frames, 0.0); }

double PitchScore::mean_cents() const {
  return fine_frames() ? cents / static_cast<double>(fine_frames()) : INFINITY;
}
double PitchScore::mean_absolute_cents() const {
  return fine_frames() ? absolute_cents / static_cast<double>(fine_frames()) : INFINITY;
}
double PitchScore::rms_cents() const {
  return fine_frames() ? std::sqrt(squared_cents / static_cast<double>(fine_frames())) : INFINITY;
}

}  // namespace lasyn::testing_support
