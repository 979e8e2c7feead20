#include "run/run_stages.hpp"

#include <fmt/format.h>

#include "core/console.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/sha256.hpp"
#include "core/stopwatch.hpp"

namespace lasyn {
namespace fs = std::filesystem;

fs::path RunStages::stamp(const std::string& name) const { return dir_ / (name + ".key"); }

bool RunStages::run(const std::string& name, const std::string& key,
                    const std::vector<fs::path>& outputs, const std::function<void()>& work) {
  const fs::path file = stamp(name);
  bool current = fs::is_regular_file(file) && read_file(file) == key + "\n";
  for (const fs::path& output : outputs) current = current && fs::exists(output);
  if (current) {
    console().print(fmt::format("== {}: up to date\n", name));
    timings_.push_back({name, 0.0, true});
    return false;
  }
  console().print(fmt::format("== {}\n", name));
  fs::remove(file);  // until the stage is done again
  Stopwatch clock;
  work();
  timings_.push_back({name, clock.seconds(), false});
  write_file(file, key + "\n");
  return true;
}

void RunStages::record(const std::string& name, double seconds, bool skipped) {
  timings_.push_back({name, seconds, skipped});
}

std::string next_stage_key(const std::string& previous, const std::string& settings) {
  return sha256_hex(previous + "\n" + settings);
}

}  // namespace lasyn
