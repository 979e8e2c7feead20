#include "corpus/stats/bout_structure.hpp"

#include <gtest/gtest.h>

namespace lasyn {
namespace {

// Builds contiguous labels from (name, milliseconds) pairs.
std::vector<Label> labels(std::initializer_list<std::pair<const char*, int>> phones) {
  std::vector<Label> result;
  std::int64_t t = 0;
  for (const auto& [name, ms] : phones) {
    result.push_back({t, t + ms * 10000, name, {}});
    t += ms * 10000;
  }
  return result;
}

TEST(BoutStructure, FindsSyllablesAndBouts) {
  const PhoneSet phones;
  // bout 1: h-a h-a h (voiceless) then inhalation; pause; bout 2: h-e m.
  const auto bouts = find_bouts(labels({{"sil", 500},
                                        {"h", 60},
                                        {"a", 140},
                                        {"h", 70},
                                        {"a", 130},
                                        {"h", 150},
                                        {"sil", 80},
                                        {"hin", 400},
                                        {"sil", 600},
                                        {"h", 50},
                                        {"e", 150},
                                        {"m", 200},
                                        {"sil", 300}}),
                                phones);
  ASSERT_EQ(bouts.size(), 2u);
  ASSERT_EQ(bouts[0].syllables.size(), 3u);
  EXPECT_TRUE(bouts[0].syllables[0].voiced);
  EXPECT_EQ(bouts[0].syllables[0].start, 500 * 10000);  // the onset /h/ belongs to the syllable
  EXPECT_EQ(bouts[0].syllables[0].end, 700 * 10000);
  EXPECT_FALSE(bouts[0].syllables[2].voiced);
  EXPECT_TRUE(bouts[0].inhalation);
  EXPECT_EQ(bouts[0].inhalation_time, 400 * 10000);
  EXPECT_EQ(bouts[0].end, 1530 * 10000);
  // 3 syllables from 0.5 s to 1.05 s.
  EXPECT_NEAR(bouts[0].syllable_rate(), 3 / 0.55, 1e-9);
  ASSERT_EQ(bouts[1].syllables.size(), 2u);  // h-e, and the nasal m on its own
  EXPECT_FALSE(bouts[1].inhalation);
}

TEST(BoutStructure, ShortSilencesDoNotSplitABout) {
  const auto bouts =
      find_bouts(labels({{"h", 60}, {"a", 140}, {"sil", 150}, {"h", 60}, {"a", 140}}), PhoneSet{});
  ASSERT_EQ(bouts.size(), 1u);
  EXPECT_EQ(bouts[0].syllables.size(), 2u);
}

TEST(BoutStructure, SilenceOnlyHasNoBouts) {
  EXPECT_TRUE(find_bouts(labels({{"sil", 3000}}), PhoneSet{}).empty());
  EXPECT_EQ(BoutSpan{}.syllable_rate(), 0.0);
}

}  // namespace
}  // namespace lasyn
