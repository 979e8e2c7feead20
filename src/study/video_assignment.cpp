#include "study/video_assignment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <utility>

#include "core/error.hpp"

namespace lasyn {
namespace {

void shuffle(std::vector<std::size_t>& items, Rng& rng) {
  for (std::size_t i = items.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(rng.next_u64() % i);
    std::swap(items[i - 1], items[j]);
  }
}

// How many videos of each condition: count / conditions each, and one more for the
// conditions that have had the fewest assignments (ties by the generator), so that over many
// participants every condition gets its share.
std::map<std::string, int> condition_quotas(const std::vector<AssignableVideo>& pool, int count,
                                            Rng& rng) {
  std::map<std::string, long> held;
  for (const AssignableVideo& v : pool) held[v.condition] += v.assignments;
  std::vector<std::pair<long, std::uint64_t>> order;  // (assignments, tie-break)
  std::vector<std::string> names;
  for (const auto& [name, assignments] : held) {
    names.push_back(name);
    order.emplace_back(assignments, rng.next_u64());
  }
  std::vector<std::size_t> ranks(names.size());
  std::iota(ranks.begin(), ranks.end(), 0);
  std::sort(ranks.begin(), ranks.end(),
            [&](std::size_t a, std::size_t b) { return order[a] < order[b]; });
  const int conditions = static_cast<int>(names.size());
  std::map<std::string, int> quotas;
  for (int rank = 0; rank < conditions; ++rank)
    quotas[names[ranks[rank]]] = count / conditions + (rank < count % conditions ? 1 : 0);
  return quotas;
}

class Selection {
 public:
  Selection(const std::vector<AssignableVideo>& pool, bool one_per_laugh)
      : pool_(pool), one_per_laugh_(one_per_laugh), taken_(pool.size(), false) {}

  // Takes candidates in order while `fits` allows and fewer than `count` are chosen.
  template <typename Fits>
  void take(const std::vector<std::size_t>& candidates, int count, Fits fits) {
    for (const std::size_t i : candidates) {
      if (static_cast<int>(chosen_.size()) == count) return;
      if (taken_[i] || (one_per_laugh_ && laughs_.count(pool_[i].utterance)) || !fits(i)) continue;
      taken_[i] = true;
      laughs_.insert(pool_[i].utterance);
      chosen_.push_back(i);
    }
  }
  std::vector<std::size_t>& chosen() { return chosen_; }

 private:
  const std::vector<AssignableVideo>& pool_;
  bool one_per_laugh_;
  std::vector<bool> taken_;
  std::set<std::string> laughs_;
  std::vector<std::size_t> chosen_;
};

std::vector<std::size_t> fewest_first(const std::vector<AssignableVideo>& pool, Rng& rng) {
  std::vector<std::uint64_t> tie(pool.size());
  for (std::uint64_t& t : tie) t = rng.next_u64();
  std::vector<std::size_t> order(pool.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::pair(pool[a].assignments, tie[a]) < std::pair(pool[b].assignments, tie[b]);
  });
  return order;
}

}  // namespace

std::vector<std::size_t> draw_videos(const std::vector<AssignableVideo>& pool, int count,
                                     const AssignmentDesign& design, Rng& rng) {
  Selection selection(pool, design.one_condition_per_laugh);
  const auto any = [](std::size_t) { return true; };
  if (design.rule == AssignmentRule::random) {
    std::vector<std::size_t> order(pool.size());
    std::iota(order.begin(), order.end(), 0);
    shuffle(order, rng);
    selection.take(order, count, any);
  } else {
    const std::vector<std::size_t> order = fewest_first(pool, rng);
    std::map<std::string, int> quotas = condition_quotas(pool, count, rng);
    selection.take(order, count, [&](std::size_t i) { return quotas[pool[i].condition]-- > 0; });
    // A condition with too few videos leaves its share to the others.
    selection.take(order, count, any);
  }
  std::vector<std::size_t>& chosen = selection.chosen();
  if (static_cast<int>(chosen.size()) < count)
    throw Error(
        fmt::format("the study cannot give {} videos to a participant: only {} of its {} "
                    "videos can be drawn together{}",
                    count, chosen.size(), pool.size(),
                    design.one_condition_per_laugh ? " with one condition per laugh" : ""));
  shuffle(chosen, rng);
  return chosen;
}

}  // namespace lasyn
