#pragma once

// lasyn's generated parameters and voices next to hts_engine's, for the integration tests that
// run both (the oracle itself is tests/support/hts_engine_oracle.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "formats/htsvoice.hpp"
#include "synth/voice_generation.hpp"

namespace lasyn::testing_support {

// hts_engine has no switch for GV, so runs without it use a copy of the voice with USE_GV off.
inline HtsVoice without_gv(const HtsVoice& voice) {
  HtsVoice copy = voice;
  for (HtsStream& s : copy.streams) {
    s.use_gv = false;
    s.gv = {};
  }
  return copy;
}

// Stream 0 of `g` (spectrum_size columns) against hts_engine's -om values and stream 1 (MSD log
// F0) against its -of values: every spectrum value and every voiced log F0 within 1e-4, the
// voicing identical, unvoiced frames holding kHtsUnvoiced on both sides. Prints the largest
// differences, naming the spectrum `spectrum_name`. Returns the number of voiced frames.
inline int expect_parameters_match(const GeneratedParameters& g, const std::vector<float>& om,
                                   const std::vector<float>& of, Eigen::Index spectrum_size,
                                   const std::string& spectrum_name) {
  const Eigen::MatrixXd& spectrum = g.streams.at(0);
  const Eigen::MatrixXd& lf0 = g.streams.at(1);
  EXPECT_EQ(spectrum.cols(), spectrum_size);
  EXPECT_EQ(static_cast<std::size_t>(spectrum.size()), om.size());
  EXPECT_EQ(static_cast<std::size_t>(lf0.size()), of.size());
  if (static_cast<std::size_t>(spectrum.size()) != om.size() ||
      static_cast<std::size_t>(lf0.size()) != of.size() || spectrum.cols() != spectrum_size)
    return 0;
  double worst_spectrum = 0.0, worst_lf0 = 0.0;
  int voiced = 0, voicing_mismatches = 0;
  for (Eigen::Index t = 0; t < spectrum.rows(); ++t) {
    for (Eigen::Index d = 0; d < spectrum_size; ++d)
      worst_spectrum =
          std::max(worst_spectrum, std::abs(spectrum(t, d) - om[t * spectrum_size + d]));
    const bool hts_voiced = of[t] > -1e9f;
    if (hts_voiced != g.voiced[1][t]) {
      ++voicing_mismatches;
      continue;
    }
    if (!hts_voiced) {
      EXPECT_EQ(of[t], static_cast<float>(kHtsUnvoiced)) << t;
      EXPECT_EQ(lf0(t, 0), kHtsUnvoiced) << t;
      continue;
    }
    ++voiced;
    worst_lf0 = std::max(worst_lf0, std::abs(lf0(t, 0) - of[t]));
  }
  EXPECT_EQ(voicing_mismatches, 0);
  EXPECT_LT(worst_spectrum, 1e-4);
  EXPECT_LT(worst_lf0, 1e-4);
  std::cout << "  " << spectrum.rows() << " frames, " << voiced
            << " voiced; largest differences: " << spectrum_name << " " << worst_spectrum
            << ", lf0 " << worst_lf0 << "\n";
  return voiced;
}

}  // namespace lasyn::testing_support
