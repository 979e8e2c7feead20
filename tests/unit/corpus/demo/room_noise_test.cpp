#include "corpus/demo/room_noise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tests/support/audio_probes.hpp"

namespace lasyn {
namespace {

std::vector<float> room(double rate, double seconds, std::uint64_t seed = 3) {
  Rng rng(seed);
  RoomNoise noise(rate, rng);
  std::vector<float> x(static_cast<std::size_t>(seconds * rate));
  for (float& v : x) v = static_cast<float>(noise.next(rng));
  return x;
}

TEST(RoomNoise, IsAboutMinus65DbfsAtEveryRate) {
  for (double rate : {16000.0, 22050.0, 44100.0, 48000.0}) {
    EXPECT_NEAR(testing_support::db(testing_support::rms(room(rate, 4))), RoomNoise::kLevelDbfs,
                0.5)
        << rate;
  }
}

TEST(RoomNoise, IsMostlyLowFrequencyWithAMainsHum) {
  const std::vector<float> x = room(16000, 2);
  // Energies per hertz: well below the 800 Hz corner against well above it.
  const double low = testing_support::band_energy(x, 100, 500, 16000, 2) / 400;
  const double high = testing_support::band_energy(x, 3000, 7000, 16000, 2) / 4000;
  EXPECT_GT(10 * std::log10(low / high), 12);
  EXPECT_GT(testing_support::db(testing_support::dft_magnitude(x, 50, 16000) /
                                testing_support::dft_magnitude(x, 71, 16000)),
            15);
}

TEST(RoomNoise, IsDeterministicAndNeverSilent) {
  EXPECT_EQ(room(16000, 0.5), room(16000, 0.5));
  EXPECT_NE(room(16000, 0.5, 3), room(16000, 0.5, 4));
  const std::vector<float> x = room(16000, 1);
  EXPECT_LT(std::count(x.begin(), x.end(), 0.0f), 10);
}

}  // namespace
}  // namespace lasyn
