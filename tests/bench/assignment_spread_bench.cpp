// How evenly each assignment rule spreads the paper's test, 46 participants x 27 videos, over
// its 760 videos (190 laughs x 4 conditions), drawing for the participants one after another
// as `lasyn study serve` does (each draw counting the earlier ones), over 20 seeds: how many
// videos end with 0, 1, 2, ... ratings, and how far apart the conditions' totals are. The
// figures behind the README's table; they measure counts, not time.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <map>

#include "study/video_assignment.hpp"
#include "tests/bench/bench_markdown.hpp"

namespace {

using namespace lasyn;

constexpr int kLaughs = 190, kParticipants = 46, kPerParticipant = 27, kSeeds = 20;

struct Spread {
  std::map<int, double> videos_with;  // ratings -> videos, averaged over the seeds
  double condition_gap = 0;           // most- minus least-rated condition, averaged
  int fewest = 1 << 30, most = 0;     // over all seeds
};

Spread spread(const AssignmentDesign& design) {
  Spread s;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    std::vector<AssignableVideo> pool;
    for (int laugh = 0; laugh < kLaughs; ++laugh) {
      for (const char* c : {"C1", "C2", "C3", "C4"}) pool.push_back({c, std::to_string(laugh)});
    }
    for (int p = 1; p <= kParticipants; ++p) {
      Rng rng = Rng(static_cast<std::uint64_t>(seed)).fork(static_cast<std::uint64_t>(p));
      for (const std::size_t i : draw_videos(pool, kPerParticipant, design, rng))
        ++pool[i].assignments;
    }
    std::map<std::string, int> per_condition;
    for (const AssignableVideo& v : pool) {
      s.videos_with[v.assignments] += 1.0 / kSeeds;
      per_condition[v.condition] += v.assignments;
      s.fewest = std::min(s.fewest, v.assignments);
      s.most = std::max(s.most, v.assignments);
    }
    const auto [low, high] =
        std::minmax_element(per_condition.begin(), per_condition.end(),
                            [](const auto& a, const auto& b) { return a.second < b.second; });
    s.condition_gap += static_cast<double>(high->second - low->second) / kSeeds;
  }
  return s;
}

}  // namespace

int main() {
  bench::MarkdownTable table({"rule", "videos with 0 ratings", "1", "2", "3", "4 or more",
                              "fewest..most", "condition totals, max - min"});
  for (const auto& [name, rule, one_per_laugh] :
       {std::tuple("balanced (default)", AssignmentRule::balanced, false),
        std::tuple("balanced, one condition per laugh", AssignmentRule::balanced, true),
        std::tuple("random (the paper's)", AssignmentRule::random, false)}) {
    AssignmentDesign design;
    design.rule = rule;
    design.one_condition_per_laugh = one_per_laugh;
    const Spread s = spread(design);
    double four_or_more = 0;
    for (const auto& [ratings, videos] : s.videos_with) four_or_more += ratings >= 4 ? videos : 0;
    const auto with = [&](int n) {
      return fmt::format("{:.1f}", s.videos_with.count(n) ? s.videos_with.at(n) : 0.0);
    };
    table.row({name, with(0), with(1), with(2), with(3), fmt::format("{:.1f}", four_or_more),
               fmt::format("{}..{}", s.fewest, s.most), fmt::format("{:.1f}", s.condition_gap)});
    std::printf(
        "%s: %s videos unrated, %s rated once, %s twice; %d..%d ratings per video; conditions %.1f "
        "apart\n",
        name, with(0).c_str(), with(1).c_str(), with(2).c_str(), s.fewest, s.most, s.condition_gap);
  }
  bench::write_markdown_section(
      "## assignment_spread_bench: how evenly 46 x 27 ratings cover 760 videos\n\n" +
      fmt::format(
          "The paper's design drawn for {} participants in turn, {} seeds; videos by their number "
          "of "
          "ratings (mean over the seeds), the extremes over all seeds, and the gap between the "
          "most- "
          "and least-rated condition's totals (1242 ratings, 310.5 per condition if even).\n\n",
          kParticipants, kSeeds) +
      table.str());
  return 0;
}
