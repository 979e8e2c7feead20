#include "formats/run_timings_file.hpp"

#include "core/files.hpp"
#include "formats/json_document.hpp"
#include "formats/json_node.hpp"

namespace lasyn {

nlohmann::json run_timings_json(const RunTimings& t) {
  nlohmann::json stages = nlohmann::json::array();
  for (const StageTiming& s : t.stages)
    stages.push_back({{"name", s.name}, {"seconds", s.seconds}, {"skipped", s.skipped}});
  return {{"lasyn_version", t.lasyn_version},
          {"corpus", t.corpus},
          {"utterances", t.utterances},
          {"quick", t.quick},
          {"render", t.render},
          {"stages", stages}};
}

void write_run_timings(const std::filesystem::path& path, const RunTimings& timings) {
  write_file(path, run_timings_json(timings).dump(2) + "\n");
}

RunTimings parse_run_timings(std::string_view text, const std::string& file) {
  const nlohmann::json document = parse_json_document(text, file);
  const JsonNode root(document, "", file, "a run's timings");
  root.only({"lasyn_version", "corpus", "utterances", "quick", "render", "stages"});
  RunTimings t;
  t.lasyn_version = root["lasyn_version"].text();
  t.corpus = root["corpus"].string();
  t.utterances = root["utterances"].count();
  t.quick = root["quick"].boolean();
  if (const auto render = root.find("render")) t.render = render->string();
  for (const JsonNode& stage : root["stages"].elements(-1, "")) {
    stage.only({"name", "seconds", "skipped"});
    t.stages.push_back({stage["name"].text(), stage["seconds"].real(), stage["skipped"].boolean()});
  }
  return t;
}

RunTimings read_run_timings(const std::filesystem::path& path) {
  return parse_run_timings(read_file(path), path.string());
}

}  // namespace lasyn
