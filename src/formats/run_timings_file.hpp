#pragma once

// RUN/timings.json: what `lasyn run` ran, on what, and how long each stage took (the one file
// of a run that differs between two runs of the same inputs). The run report reads it back.
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace lasyn {

struct StageTiming {
  std::string name;
  double seconds = 0;
  bool skipped = false;  // its outputs were up to date
};

struct RunTimings {
  std::string lasyn_version, corpus;
  std::size_t utterances = 0;
  bool quick = false;
  std::string render;  // the render size and rates, e.g. "320 x 240, 4 spp, 25 fps"; may be empty
  std::vector<StageTiming> stages;
};

nlohmann::json run_timings_json(const RunTimings& timings);
// The JSON, indented by two, atomically.
void write_run_timings(const std::filesystem::path& path, const RunTimings& timings);
// Errors name `file` and the field.
RunTimings parse_run_timings(std::string_view text, const std::string& file);
RunTimings read_run_timings(const std::filesystem::path& path);

}  // namespace lasyn
