#include "corpus/import/import_report.hpp"

#include <fmt/format.h>

#include "face/marker_set.hpp"

namespace lasyn {
namespace {

nlohmann::json utterance_json(const UtteranceReport& u) {
  nlohmann::json long_gaps = nlohmann::json::array();
  for (const LongGap& g : u.long_gaps)
    long_gaps.push_back(
        {{"marker", g.marker}, {"first_frame", g.first_frame}, {"frames", g.frames}});
  nlohmann::json flagged = nlohmann::json::array();
  for (const auto& [first, last] : u.flagged_frames) flagged.push_back({first, last});
  return {
      {"name", u.name},
      {"sources", {{"motion", u.motion_file}, {"audio", u.audio_file}, {"labels", u.label_file}}},
      {"units", {{"file", u.units}, {"centimetres_per_unit", u.centimetres_per_unit}}},
      {"axes",
       {{"up", u.up},
        {"forward", u.forward},
        {"up_detected", u.up_detected},
        {"forward_detected", u.forward_detected}}},
      {"rate",
       {{"source_hz", u.source_rate},
        {"resampled", u.resampled},
        {"source_frames", u.source_frames},
        {"frames", u.frames}}},
      {"gaps",
       {{"count", u.gaps},
        {"frames", u.gap_frames},
        {"rigid_fills", u.rigid_fills},
        {"cubic_fills", u.cubic_fills},
        {"long", long_gaps},
        {"flagged_frames", flagged}}},
      {"markers",
       {{"carried", u.markers},
        {"rigid", u.rigid},
        {"kept", u.kept},
        {"dropped", u.dropped},
        {"unmapped", u.unmapped}}},
      {"audio", {{"rate", u.audio_rate}, {"seconds", u.audio_seconds}}},
      {"motion_seconds", u.motion_seconds},
      {"warning", u.warning}};
}

}  // namespace

nlohmann::json import_report_json(const ImportReport& report) {
  nlohmann::json utterances = nlohmann::json::array();
  for (const UtteranceReport& u : report.utterances) utterances.push_back(utterance_json(u));
  return {
      {"format", "lasyn-import-report"}, {"utterances", utterances}, {"unpaired", report.unpaired}};
}

std::string format_import_summary(const ImportReport& report) {
  std::string out;
  long frames = 0;
  for (const UtteranceReport& u : report.utterances) {
    frames += u.frames;
    out += fmt::format(
        "  {}: {} x{:g} cm, up {} ({}) forward {} ({}), {:g} Hz{} -> {} frames, {} gaps ({} "
        "frames; {} "
        "rigid, {} cubic, {} long), {} rigid, {} kept, {} dropped\n",
        u.name, u.units, u.centimetres_per_unit, u.up, u.up_detected ? "detected" : "given",
        u.forward, u.forward_detected ? "detected" : "given", u.source_rate,
        u.resampled ? " resampled" : "", u.frames, u.gaps, u.gap_frames, u.rigid_fills,
        u.cubic_fills, u.long_gaps.size(), u.rigid.size(), u.kept.size(),
        u.dropped.size() + u.unmapped.size());
    if (!u.warning.empty()) out += "  warning: " + u.warning + "\n";
  }
  for (const std::string& w : report.unpaired) out += "  warning: " + w + "\n";
  const double speed = report.seconds > 0 ? static_cast<double>(frames) / report.seconds : 0.0;
  out += fmt::format("imported {} utterances, {} frames at 100 Hz in {:.2f} s ({:.0f} frames/s)\n",
                     report.utterances.size(), frames, report.seconds, speed);
  return out;
}

std::vector<std::pair<long, long>> flagged_ranges(const std::vector<bool>& flags) {
  std::vector<std::pair<long, long>> ranges;
  for (std::size_t i = 0; i < flags.size(); ++i) {
    if (!flags[i]) continue;
    const auto f = static_cast<long>(i);
    if (!ranges.empty() && ranges.back().second == f - 1)
      ranges.back().second = f;
    else
      ranges.emplace_back(f, f);
  }
  return ranges;
}

}  // namespace lasyn
