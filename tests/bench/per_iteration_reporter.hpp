#pragma once

// A console reporter that also remembers, per benchmark, its wall-clock and CPU seconds per
// iteration (the median under --benchmark_repetitions) and its user counters, for the figures
// a benchmark prints and hands to RESULTS.md after its runs.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace lasyn::bench {

class PerIterationReporter : public benchmark::ConsoleReporter {
 public:
  struct Figures {
    double seconds = NAN, cpu_seconds = NAN;
    std::map<std::string, double> counters;
    double counter(const std::string& name) const {  // NaN when the benchmark has none so named
      const auto found = counters.find(name);
      return found == counters.end() ? NAN : found->second;
    }
  };

  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) {
      const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
      if ((run.run_type == Run::RT_Iteration || median) && run.iterations > 0) {
        Figures& f = figures_[run.run_name.str()];
        f.seconds = run.real_accumulated_time / static_cast<double>(run.iterations);
        f.cpu_seconds = run.cpu_accumulated_time / static_cast<double>(run.iterations);
        for (const auto& [name, counter] : run.counters) f.counters[name] = counter.value;
      }
    }
  }

  // NaN figures for a benchmark that did not run (filtered out).
  Figures figures(const std::string& name) const {
    const auto found = figures_.find(name);
    return found == figures_.end() ? Figures{} : found->second;
  }

 private:
  std::map<std::string, Figures> figures_;
};

}  // namespace lasyn::bench
