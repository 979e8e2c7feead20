#pragma once

// The bookkeeping of `lasyn run`: which stages are up to date, and how long each took.
//
// Each stage has a key, a hash of everything its outputs depend on: the previous stage's key
// and its own settings. A stage that finishes writes its key to OUT/stages/NAME.key; the next
// run skips it when that key is the one it would use and its outputs are all there. Stages are
// deterministic, so a stage redone with an unchanged key gives the same files and the stages
// after it stay current.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "formats/run_timings_file.hpp"

namespace lasyn {

class RunStages {
 public:
  // `dir` holds the stages' keys (the layout's stage_keys()).
  explicit RunStages(std::filesystem::path dir) : dir_(std::move(dir)) {}

  // Runs `work` unless the stage is current; prints a heading either way. Returns whether it ran.
  bool run(const std::string& name, const std::string& key,
           const std::vector<std::filesystem::path>& outputs, const std::function<void()>& work);
  // A stage that keeps its own books (stimuli, grids): always runs; `skipped` as it reports.
  void record(const std::string& name, double seconds, bool skipped);

  const std::vector<StageTiming>& timings() const { return timings_; }

 private:
  std::filesystem::path stamp(const std::string& name) const;
  std::filesystem::path dir_;
  std::vector<StageTiming> timings_;
};

// The key of a stage after `previous`, with `settings` describing the stage.
std::string next_stage_key(const std::string& previous, const std::string& settings);

}  // namespace lasyn
