#include "corpus/demo/inhalation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/support/audio_probes.hpp"

namespace lasyn {
namespace {

using testing_support::band_energy;

std::vector<float> inhale(double seconds, double level, double rate, std::uint64_t seed) {
  Rng rng(seed);
  const std::vector<double> x =
      synthesize_inhalation(static_cast<std::size_t>(seconds * rate), level, rate, rng);
  return std::vector<float>(x.begin(), x.end());
}

TEST(Inhalation, HasTheRequestedLengthAndLevel) {
  for (double level : {0.15, 0.3}) {
    const std::vector<float> x = inhale(0.4, level, 16000, 1);
    ASSERT_EQ(x.size(), 6400u);
    EXPECT_NEAR(testing_support::rms(x) / (level * kInhalationRms), 1, 1e-5);
  }
  Rng rng(1);
  EXPECT_TRUE(synthesize_inhalation(0, 0.2, 16000, rng).empty());
}

// Turbulence between about 0.5 and 5 kHz: little rumble, little hiss, even at 48 kHz.
TEST(Inhalation, IsBandLimitedNoise) {
  for (double rate : {16000.0, 48000.0}) {
    const std::vector<float> x = inhale(0.5, 0.2, rate, 2);
    const double mid = band_energy(x, 700, 4000, rate, 10);
    EXPECT_GT(10 * std::log10(mid / band_energy(x, 20, 250, rate, 10)), 12) << rate;
    EXPECT_GT(10 * std::log10(mid / band_energy(x, 6000, 7900, rate, 10)), 15) << rate;
    EXPECT_LT(testing_support::strongest_period(x, rate, 80, 700).correlation, 0.4) << rate;
  }
}

// Slow attack and slower decay: the first and last tenth are far quieter than the middle.
TEST(Inhalation, SwellsAndFades) {
  const std::vector<float> x = inhale(0.5, 0.2, 16000, 3);
  const auto part = [&](double from, double to) {
    return testing_support::db(testing_support::rms(testing_support::seconds(x, 16000, from, to)));
  };
  const double middle = part(0.2, 0.3);
  EXPECT_LT(part(0, 0.05), middle - 10);
  EXPECT_LT(part(0.45, 0.5), middle - 10);
}

TEST(Inhalation, IsDeterministic) {
  EXPECT_EQ(inhale(0.3, 0.2, 16000, 9), inhale(0.3, 0.2, 16000, 9));
  EXPECT_NE(inhale(0.3, 0.2, 16000, 9), inhale(0.3, 0.2, 16000, 10));
}

}  // namespace
}  // namespace lasyn
