#include "stimuli/stimulus_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numeric>
#include <set>

#include "core/error.hpp"
#include "core/text_lines.hpp"
#include "formats/audio_file.hpp"
#include "formats/corpus_manifest.hpp"
#include "formats/htk_label.hpp"

namespace lasyn {
namespace fs = std::filesystem;

namespace {

bool has_sound(const fs::path& lab, const PhoneSet& phones) {
  const std::vector<Label> labels = read_labels(lab);
  return std::any_of(labels.begin(), labels.end(), [&](const Label& label) {
    return phones.category(label.name) != PhoneSet::Category::Silence;
  });
}

std::set<std::string> visual_classes(const fs::path& lab) {
  std::set<std::string> classes;
  for (const Label& label : read_labels(lab)) classes.insert(label.name);
  return classes;
}

std::string joined(const std::set<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text.empty() ? "none" : text;
}

fs::path required(const fs::path& path, const std::string& made_by) {
  if (!fs::is_regular_file(path))
    throw Error(path.string(),
                "missing: the synthesized track of an eligible laugh (" + made_by + " makes it)");
  return path;
}

}  // namespace

StimulusPlan plan_stimuli(const WorkLayout& layout) {
  const CorpusManifest manifest = read_corpus_manifest(layout.corpus);
  StimulusPlan plan;
  plan.utterances = manifest.utterances.size();
  for (const CorpusUtterance& u : manifest.utterances) {
    if (!has_sound(layout.corpus / u.lab, manifest.phones)) {
      plan.left_out.push_back({u.name, "no sound: its phonetic transcription is silence only"});
      continue;
    }
    const std::set<std::string> classes = visual_classes(layout.visual().label(u.name));
    if (classes.size() < 3) {
      plan.left_out.push_back(
          {u.name, fmt::format("its visual transcription has {} class{} ({}), fewer than three",
                               classes.size(), classes.size() == 1 ? "" : "es", joined(classes))});
      continue;
    }
    StimulusLaugh laugh;
    laugh.name = u.name;
    laugh.original_motion = layout.corpus / u.bvh;
    laugh.original_audio = layout.corpus / u.wav;
    laugh.synthesized_motion =
        required(layout.synth_visual / (u.name + ".bvh"), "lasyn synth --modality visual");
    laugh.synthesized_audio =
        required(layout.synth_audio / (u.name + ".wav"), "lasyn synth --modality audio");
    laugh.seconds = read_audio_duration(laugh.original_audio);
    if (!(laugh.seconds > 0)) throw Error(laugh.original_audio.string(), "holds no samples");
    plan.laughs.push_back(std::move(laugh));
  }
  return plan;
}

std::vector<std::size_t> shard_laughs(const StimulusPlan& plan, int index, int count) {
  std::vector<std::size_t> order(plan.laughs.size());
  std::iota(order.begin(), order.end(), 0);
  // Render cost is proportional to the frames, hence to the duration.
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return plan.laughs[a].seconds > plan.laughs[b].seconds;
  });
  std::vector<double> load(static_cast<std::size_t>(count), 0.0);
  std::vector<std::size_t> mine;
  for (std::size_t laugh : order) {
    const auto lightest =
        static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    load[lightest] += plan.laughs[laugh].seconds;
    if (lightest + 1 == static_cast<std::size_t>(index)) mine.push_back(laugh);
  }
  std::sort(mine.begin(), mine.end());
  return mine;
}

std::pair<int, int> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const auto bad = [&] {
    return Error("--shard '" + text + "': expected I/N with 1 <= I <= N, e.g. 2/8");
  };
  if (slash == std::string::npos) throw bad();
  const std::optional<std::int64_t> index = parse_int64(text.substr(0, slash));
  const std::optional<std::int64_t> count = parse_int64(text.substr(slash + 1));
  if (!index || !count || *count < 1 || *count > 100000 || *index < 1 || *index > *count)
    throw bad();
  return {static_cast<int>(*index), static_cast<int>(*count)};
}

}  // namespace lasyn
