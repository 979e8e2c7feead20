#include "formats/corpus_stats_file.hpp"

#include "core/files.hpp"
#include "formats/distribution_json.hpp"
#include "formats/json_document.hpp"
#include "formats/json_node.hpp"

namespace lasyn {
namespace {

constexpr std::array<const char*, 3> kClasses{"N", "B", "L"};
constexpr std::array<const char*, 3> kRotations{"pitch", "yaw", "roll"};

nlohmann::json classes_json(const CorpusStatsSummary::VisualClasses& v) {
  nlohmann::json classes = {{"source", v.source},
                            {"fewer_than_three_classes", v.fewer_than_three_classes}};
  for (int c = 0; c < 3; ++c) {
    classes["frame_fraction"][kClasses[c]] = v.frame_fraction[c];
    classes["lip_gap_cm"][kClasses[c]] = to_json(v.lip_gap_cm[c]);
  }
  classes["sequences"] = v.sequences;
  return classes;
}

CorpusStatsSummary::VisualClasses read_classes(const JsonNode& node) {
  node.only({"source", "fewer_than_three_classes", "frame_fraction", "lip_gap_cm", "sequences"});
  CorpusStatsSummary::VisualClasses v;
  v.source = node["source"].string();
  v.fewer_than_three_classes = node["fewer_than_three_classes"].count();
  for (int c = 0; c < 3; ++c) {
    v.frame_fraction[c] = node["frame_fraction"][kClasses[c]].real();
    v.lip_gap_cm[c] = read_distribution(node["lip_gap_cm"][kClasses[c]]);
  }
  for (const auto& [sequence, count] : node["sequences"].members())
    v.sequences[sequence] = count.count();
  return v;
}

CorpusStatsSummary::F0AgainstTruth read_f0_truth(const JsonNode& node) {
  node.only({"frames", "both_voiced", "gross_error_rate", "voicing_agreement"});
  return {node["frames"].count(), node["both_voiced"].count(), node["gross_error_rate"].real(),
          node["voicing_agreement"].real()};
}

void read_seconds(const JsonNode& root, CorpusStatsSummary& s) {
  const JsonNode visual = root["visual_seconds"], audible = root["audible_seconds"];
  visual.only({"total", "per_utterance"});
  audible.only({"total", "per_utterance", "per_sounding_utterance"});
  s.visual_seconds = visual["total"].real();
  s.visual_seconds_per_utterance = read_distribution(visual["per_utterance"]);
  s.audible_seconds = audible["total"].real();
  s.audible_seconds_per_utterance = read_distribution(audible["per_utterance"]);
  s.audible_seconds_per_sounding_utterance = read_distribution(audible["per_sounding_utterance"]);
}

void read_phonetics(const JsonNode& root, CorpusStatsSummary& s) {
  for (const auto& [phone, tally] : root["phones"].members()) {
    tally.only({"count", "seconds"});
    s.phones[phone] = {tally["count"].count(), tally["seconds"].real()};
  }
  s.bouts = root["bouts"].count();
  s.syllables = root["syllables"].count();
  s.voiceless_syllables = root["voiceless_syllables"].count();
  s.syllable_rate = read_distribution(root["syllable_rate"]);
  s.inhalation_seconds = read_distribution(root["inhalation_seconds"]);
}

}  // namespace

nlohmann::json corpus_stats_json(const CorpusStatsSummary& s) {
  nlohmann::json phones = nlohmann::json::object();
  for (const auto& [name, tally] : s.phones)
    phones[name] = {{"count", tally.count}, {"seconds", tally.seconds}};
  nlohmann::json rotation;
  for (int a = 0; a < 3; ++a) rotation[kRotations[a]] = to_json(s.head_rotation_range_degrees[a]);
  nlohmann::json j = {
      {"corpus", s.corpus},
      {"utterances", s.utterances},
      {"audio_rate", s.audio_rate},
      {"motion_rate", s.motion_rate},
      {"visual_seconds",
       {{"total", s.visual_seconds}, {"per_utterance", to_json(s.visual_seconds_per_utterance)}}},
      {"audible_seconds",
       {{"total", s.audible_seconds},
        {"per_utterance", to_json(s.audible_seconds_per_utterance)},
        {"per_sounding_utterance", to_json(s.audible_seconds_per_sounding_utterance)}}},
      {"silent_utterances", s.silent_utterances},
      {"duration_mismatches", s.duration_mismatches},
      {"audio_mixed_down", s.audio_mixed_down},
      {"phones", phones},
      {"bouts", s.bouts},
      {"syllables", s.syllables},
      {"voiceless_syllables", s.voiceless_syllables},
      {"syllable_rate", to_json(s.syllable_rate)},
      {"inhalation_seconds", to_json(s.inhalation_seconds)},
      {"f0", to_json(s.f0)},
      {"voiced_fraction_of_audible_frames", s.voiced_fraction_of_audible_frames},
      {"head_rotation_range_degrees", rotation},
  };
  if (s.visual_classes) j["visual_classes"] = classes_json(*s.visual_classes);
  if (const auto& t = s.f0_against_truth) {
    j["f0_against_truth"] = {{"frames", t->frames},
                             {"both_voiced", t->both_voiced},
                             {"gross_error_rate", t->gross_error_rate},
                             {"voicing_agreement", t->voicing_agreement}};
  }
  return j;
}

CorpusStatsSummary parse_corpus_stats(std::string_view text, const std::string& file) {
  const nlohmann::json document = parse_json_document(text, file);
  const JsonNode root(document, "", file, "the corpus statistics");
  root.only({"corpus",
             "utterances",
             "audio_rate",
             "motion_rate",
             "visual_seconds",
             "audible_seconds",
             "silent_utterances",
             "duration_mismatches",
             "audio_mixed_down",
             "phones",
             "bouts",
             "syllables",
             "voiceless_syllables",
             "syllable_rate",
             "inhalation_seconds",
             "f0",
             "voiced_fraction_of_audible_frames",
             "head_rotation_range_degrees",
             "visual_classes",
             "f0_against_truth"});
  CorpusStatsSummary s;
  s.corpus = root["corpus"].string();
  s.utterances = root["utterances"].count();
  s.audio_rate = root["audio_rate"].real();
  s.motion_rate = root["motion_rate"].real();
  read_seconds(root, s);
  s.silent_utterances = root["silent_utterances"].count();
  s.duration_mismatches = root["duration_mismatches"].count();
  s.audio_mixed_down = root["audio_mixed_down"].count();
  read_phonetics(root, s);
  s.f0 = read_distribution(root["f0"]);
  s.voiced_fraction_of_audible_frames = root["voiced_fraction_of_audible_frames"].real();
  const JsonNode rotation = root["head_rotation_range_degrees"];
  rotation.only({"pitch", "yaw", "roll"});
  for (int a = 0; a < 3; ++a)
    s.head_rotation_range_degrees[a] = read_distribution(rotation[kRotations[a]]);
  if (const auto classes = root.find("visual_classes")) s.visual_classes = read_classes(*classes);
  if (const auto truth = root.find("f0_against_truth")) s.f0_against_truth = read_f0_truth(*truth);
  return s;
}

void write_corpus_stats(const std::filesystem::path& path, const CorpusStatsSummary& summary) {
  write_file(path, corpus_stats_json(summary).dump(2) + "\n");
}

CorpusStatsSummary read_corpus_stats(const std::filesystem::path& path) {
  return parse_corpus_stats(read_file(path), path.string());
}

}  // namespace lasyn
