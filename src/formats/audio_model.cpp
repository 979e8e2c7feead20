#include "formats/audio_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "core/files.hpp"
#include "formats/json_document.hpp"
#include "formats/json_node.hpp"

namespace lasyn {
namespace {

using nlohmann::json;

void read_f0(const JsonNode& f0, AudioModel& m) {
  f0.only({"min", "max", "voicing_threshold"});
  m.min_f0 = f0["min"].positive();
  m.max_f0 = f0["max"].positive();
  if (m.max_f0 <= m.min_f0) f0["max"].fail("must exceed /f0/min");
  if (m.max_f0 > m.sample_rate / 2.0) f0["max"].fail("must not exceed half the sample rate");
  m.voicing_threshold = f0["voicing_threshold"].positive();
  if (m.voicing_threshold >= 1) f0["voicing_threshold"].fail("must be below 1");
}

void read_contexts(const JsonNode& contexts, AudioModel& m) {
  contexts.only({"pause_units", "min_pause_seconds"});
  m.pause_units.clear();
  for (const JsonNode& unit : contexts["pause_units"].elements(-1, ""))
    m.pause_units.push_back(unit.text());
  const double pause = contexts["min_pause_seconds"].number();
  if (pause < 0) contexts["min_pause_seconds"].fail("must not be negative");
  m.min_pause_seconds = pause;
}

AudioModel parse_root(const JsonNode& root) {
  root.only({"format", "version", "sample_rate", "frame_period", "window_length", "spectrum",
             "order", "alpha", "f0", "corpus", "contexts"});
  if (root["format"].text() != kAudioModelFormat)
    root["format"].fail("must be \"" + std::string(kAudioModelFormat) + "\"");
  if (root["version"].integer() != kAudioModelVersion)
    root["version"].fail(fmt::format("must be {}", kAudioModelVersion));
  AudioModel m;
  m.sample_rate = root["sample_rate"].integer(1000, 384000);
  m.window_length = root["window_length"].integer(2, m.sample_rate);
  m.frame_period = root["frame_period"].integer(1, m.window_length);
  m.spectrum = root["spectrum"].text();
  if (m.spectrum != "cheaptrick" && m.spectrum != "mcep")
    root["spectrum"].fail("must be \"cheaptrick\" or \"mcep\"");
  m.order = root["order"].integer(1, 255);
  m.alpha = root["alpha"].number();
  if (!(std::abs(m.alpha) < 1)) root["alpha"].fail("must lie strictly between -1 and 1");
  read_f0(root["f0"], m);
  m.corpus = root["corpus"].text();
  read_contexts(root["contexts"], m);
  return m;
}

}  // namespace

AudioModel parse_audio_model(std::string_view text, const std::string& file) {
  const json root = parse_json_document(text, file);
  return parse_root(JsonNode(root, "", file, "an audio model"));
}

AudioModel read_audio_model(const std::filesystem::path& path) {
  return parse_audio_model(read_file(path), path.string());
}

std::string format_audio_model(const AudioModel& m) {
  json root = json::object();
  root["format"] = kAudioModelFormat;
  root["version"] = kAudioModelVersion;
  root["sample_rate"] = m.sample_rate;
  root["frame_period"] = m.frame_period;
  root["window_length"] = m.window_length;
  root["spectrum"] = m.spectrum;
  root["order"] = m.order;
  root["alpha"] = m.alpha;
  root["f0"] = {{"min", m.min_f0}, {"max", m.max_f0}, {"voicing_threshold", m.voicing_threshold}};
  root["corpus"] = m.corpus.string();
  root["contexts"] = {{"pause_units", m.pause_units}, {"min_pause_seconds", m.min_pause_seconds}};
  return root.dump(2) + "\n";
}

void write_audio_model(const std::filesystem::path& path, const AudioModel& model) {
  const std::string text = format_audio_model(model);
  // A model that would not read back is a bug upstream: refuse it before it reaches the disk.
  parse_audio_model(text, path.string());
  write_file(path, text);
}

}  // namespace lasyn
