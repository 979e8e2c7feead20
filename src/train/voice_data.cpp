#include "train/voice_data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/error.hpp"
#include "formats/audio_model.hpp"
#include "formats/htk_parameters.hpp"
#include "formats/visual_model.hpp"
#include "synth/audio_features.hpp"
#include "synth/state_durations.hpp"

namespace lasyn {

namespace fs = std::filesystem;

int label_frame(std::int64_t time, const VoiceData& data) {
  return static_cast<int>(
      std::floor(label_time_to_frame(double(time), data.sampling_rate, data.frame_period) + 0.5));
}

namespace {

std::vector<std::string> transcribed_utterances(const fs::path& lab_dir) {
  if (!fs::is_directory(lab_dir))
    throw Error(lab_dir.string() + ": no such directory (run lasyn prepare first)");
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(lab_dir))
    if (entry.path().extension() == ".lab") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  if (names.empty()) throw Error(lab_dir.string() + ": no transcriptions");
  return names;
}

void read_transcriptions(VoiceData& data) {
  data.names = transcribed_utterances(data.files.labels());
  for (const std::string& name : data.names)
    data.mono.push_back(read_labels(data.files.label(name)));
}

VoiceData read_visual_data(const ModalityFiles& files) {
  VoiceData data;
  data.modality = "visual";
  data.files = files;
  const VisualModel model = read_visual_model(files.model());
  data.frame_rate = model.frame_rate;
  data.frame_period = static_cast<int>(std::lround(data.sampling_rate / data.frame_rate));
  data.layout.streams = {{"FACE", model.components(), false}, {"HEAD", 6, false}};
  data.context.pause_units = {"N"};
  read_transcriptions(data);
  for (const std::vector<Label>& labels : data.mono) {
    std::set<std::string> classes;
    for (const Label& label : labels) classes.insert(label.name);
    data.trainable.push_back(classes.size() >= 3);
  }
  return data;
}

VoiceData read_audio_data(const ModalityFiles& files) {
  VoiceData data;
  data.modality = "audio";
  data.files = files;
  const AudioModel model = read_audio_model(files.model());
  data.sampling_rate = model.sample_rate;
  data.frame_period = model.frame_period;
  data.frame_rate = model.frame_rate();
  data.layout = audio_layout(model.order);
  data.context.pause_units = {model.pause_units.begin(), model.pause_units.end()};
  data.context.min_pause_seconds = model.min_pause_seconds;
  data.stream_options = {fmt::format("ALPHA={}", model.alpha), ""};
  data.gv_without_pauses = true;
  read_transcriptions(data);
  for (const std::vector<Label>& labels : data.mono)
    data.trainable.push_back(std::any_of(labels.begin(), labels.end(), [&](const Label& l) {
      return data.context.pause_units.count(l.name) == 0;
    }));
  return data;
}

}  // namespace

VoiceData read_voice_data(const WorkLayout& layout, const std::string& modality) {
  const ModalityFiles files = layout.modality(modality);
  return modality == "visual" ? read_visual_data(files) : read_audio_data(files);
}

TrainingUtterance load_training_utterance(const VoiceData& data, std::size_t index) {
  const std::string& name = data.names[index];
  const fs::path file = data.files.observation(name);
  const HtkParameters p = read_htk_parameters(file);
  if (p.dimension != data.layout.width())
    throw Error(fmt::format("{}: {} values per frame, the {} layout has {}", file.string(),
                            p.dimension, data.modality, data.layout.width()));
  if (std::abs(p.sample_period - kHtkUnitsPerSecond / data.frame_rate) > 1)
    throw Error(
        fmt::format("{}: frame period {} (100 ns units) disagrees with {}'s {:f} frames "
                    "per second",
                    file.string(), p.sample_period, data.modality, data.frame_rate));
  TrainingUtterance utt{name, Eigen::MatrixXd(p.frames(), p.dimension), {}};
  for (std::size_t t = 0; t < p.frames(); ++t)
    for (int i = 0; i < p.dimension; ++i) utt.frames(t, i) = p.data[t * p.dimension + i];
  for (const Label& label : data.mono[index]) {
    const int start = label_frame(label.start, data);
    if (start >= utt.frames.rows())
      throw Error(fmt::format("{}: label '{}' starts at frame {}, past the {} frames of {}",
                              data.files.label(name).string(), label.name, start, utt.frames.rows(),
                              file.string()));
    utt.label_starts.push_back(start);
  }
  return utt;
}

}  // namespace lasyn
