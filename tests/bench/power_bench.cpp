// How fast `lasyn study power` runs: replicates per second of the paper's test (46
// participants x 27 of 760 videos, three questions, both analyses) on every core, one count at
// a time, and the projected time of the README's run, 1,000 replicates at 10, 20, ..., 100
// participants; with the power found, so that a slow run can be told from a wrong one.
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "analysis/power_analysis.hpp"

namespace {

using namespace lasyn;

constexpr int kLaughs = 190, kReplicates = 40;

PowerOptions paper_options(std::vector<int> participants) {
  PowerOptions o;
  for (int laugh = 0; laugh < kLaughs; ++laugh)
    for (const char* c : {"C1", "C2", "C3", "C4"}) o.videos.push_back({c, std::to_string(laugh)});
  o.participants = std::move(participants);
  o.replicates = kReplicates;
  return o;
}

// Seconds per replicate at each count alone.
double seconds_per_replicate(int participants, double& power_tukey, double& power_mixed) {
  const auto start = std::chrono::steady_clock::now();
  const PowerResult r = run_power_analysis(paper_options({participants}));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  for (const PowerCount& c : r.counts) {
    if (c.question != "Q1" || c.pair != "all") continue;
    (c.analysis == "tukey_hsd" ? power_tukey : power_mixed) = double(c.significant) / c.replicates;
  }
  return seconds / kReplicates;
}

}  // namespace

int main() {
  std::printf("power_bench: %d replicates per count, %u threads, 760 videos, 27 per participant\n",
              kReplicates, std::thread::hardware_concurrency());
  double total = 0;
  for (int n = 10; n <= 100; n += 10) {
    double tukey = 0, mixed = 0;
    const double each = seconds_per_replicate(n, tukey, mixed);
    // The run simulates each replicate's largest study once and tests every count's prefix.
    total += each * 1000;
    std::printf(
        "%3d participants: %6.1f replicates/s (%.1f ms each); P(all 6 pairs, Q1): Tukey HSD "
        "%.2f, mixed model %.2f\n",
        n, 1 / each, 1000 * each, tukey, mixed);
  }
  double tukey = 0, mixed = 0;
  const double at46 = seconds_per_replicate(46, tukey, mixed);
  std::printf("46 participants: %.1f replicates/s; P(all 6 pairs, Q1): Tukey %.2f, mixed %.2f\n",
              1 / at46, tukey, mixed);
  std::printf("projected: 1000 replicates x 10 counts (10:100:10) in %.0f s (%.1f min)\n", total,
              total / 60);
  return 0;
}
