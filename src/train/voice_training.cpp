#include "train/voice_training.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"
#include "core/rng.hpp"
#include "core/stopwatch.hpp"
#include "core/svg_plot.hpp"
#include "formats/audio_model.hpp"
#include "formats/question_file.hpp"
#include "synth/voice_export.hpp"
#include "train/voice_data.hpp"
#include "train/voice_eigenresidual.hpp"

namespace lasyn {

namespace fs = std::filesystem;

std::vector<std::string> held_out_names(const std::vector<std::string>& names, double fraction,
                                        std::uint64_t seed) {
  if (!(fraction >= 0 && fraction < 1)) throw Error("hold-out fraction must be in [0, 1)");
  std::vector<std::string> shuffled = names;
  Rng rng(seed);
  for (std::size_t i = shuffled.size(); i > 1; --i)
    std::swap(shuffled[i - 1], shuffled[static_cast<std::size_t>(rng.integer(0, int(i) - 1))]);
  shuffled.resize(static_cast<std::size_t>(std::lround(fraction * double(names.size()))));
  std::sort(shuffled.begin(), shuffled.end());
  return shuffled;
}

namespace {

std::string lines(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += item + "\n";
  return out;
}

Plot likelihood_plot(const TrainedVoice& voice) {
  Plot plot;
  plot.title = "Training log-likelihood";
  plot.x_label = "EM iteration (all stages in turn)";
  plot.y_label = "log-likelihood per frame";
  plot.integer_x_ticks = true;
  int x = 0;
  for (const StageLog& stage : voice.stages) {
    PlotSeries series;
    series.label = stage.name;
    for (double ll : stage.log_likelihood) {
      series.x.push_back(x++);
      series.y.push_back(ll);
    }
    --x;  // the next stage starts where this one ended
    plot.series.push_back(series);
  }
  return plot;
}

std::string training_csv(const TrainedVoice& voice) {
  std::string out = "stage,iteration,log_likelihood_per_frame\n";
  for (const StageLog& stage : voice.stages)
    for (std::size_t i = 0; i < stage.log_likelihood.size(); ++i)
      out += fmt::format("{},{},{:.6f}\n", stage.name, i, stage.log_likelihood[i]);
  return out;
}

std::string split_csv(const VoiceData& data, const std::vector<std::string>& held_out) {
  std::string out = "utterance,set\n";
  for (std::size_t u = 0; u < data.names.size(); ++u) {
    const bool held = std::binary_search(held_out.begin(), held_out.end(), data.names[u]);
    out += data.names[u] + "," +
           (!data.trainable[u] ? "untrainable"
            : held             ? "held-out"
                               : "train") +
           "\n";
  }
  return out;
}

void write_voice_dir(const VoiceFiles& files, const VoiceData& data,
                     const std::vector<std::vector<Label>>& full, const TrainingData& training,
                     const std::vector<HtsQuestion>& questions, const VoiceTrainingResult& r) {
  VoiceExportOptions exported;
  exported.sampling_frequency = data.sampling_rate;
  exported.frame_period = data.frame_period;
  exported.stream_options = data.stream_options;
  if (data.gv_without_pauses)
    for (const std::string& unit : data.context.pause_units)
      exported.gv_off_context.push_back("*-" + unit + "+*");
  exported.comment = "lasyn " + data.modality + " voice";
  write_htsvoice(files.htsvoice(), export_voice(r.voice, exported));
  write_question_file(files.dir / "questions.hed", questions);
  std::vector<std::string> full_list, mono_list, scp;
  for (std::size_t u = 0; u < data.names.size(); ++u) {
    write_labels(files.dir / "full" / (data.names[u] + ".lab"), full[u]);
    for (const Label& l : full[u]) full_list.push_back(l.name);
    for (const Label& l : data.mono[u]) mono_list.push_back(l.name);
  }
  for (const TrainingUtterance& utt : training.utterances)
    scp.push_back("cmp/" + utt.name + ".cmp");  // relative to WORK/<modality>
  for (auto* list : {&full_list, &mono_list}) {
    std::sort(list->begin(), list->end());
    list->erase(std::unique(list->begin(), list->end()), list->end());
  }
  write_file(files.dir / "lists" / "full.list", lines(full_list));
  write_file(files.dir / "lists" / "mono.list", lines(mono_list));
  write_file(files.dir / "train.scp", lines(scp));
  write_file(files.dir / "split.csv", split_csv(data, r.held_out));
  write_file(files.dir / "training.csv", training_csv(r.voice));
  write_file(files.likelihood_plot(), format_svg_plot(likelihood_plot(r.voice)));
  write_voice_summary(files.summary(), summarize_voice_training(r));
  if (r.eigenresidual) write_eigenresidual(files.eigenresidual(), r.eigenresidual->eigenresidual);
}

// The training utterances' observations, units and full contexts.
TrainingData load_training_data(const VoiceData& data, const std::vector<std::vector<Label>>& full,
                                const std::vector<std::size_t>& index, unsigned threads) {
  TrainingData training;
  training.layout = data.layout;
  training.utterances.resize(index.size());
  parallel_for(
      index.size(),
      [&](std::size_t i) { training.utterances[i] = load_training_utterance(data, index[i]); },
      threads);
  for (std::size_t u : index) {
    training.units.emplace_back();
    training.contexts.emplace_back();
    for (std::size_t l = 0; l < full[u].size(); ++l) {
      training.units.back().push_back(data.mono[u][l].name);
      training.contexts.back().push_back(full[u][l].name);
    }
  }
  return training;
}

}  // namespace

VoiceTrainingResult train_modality(const WorkLayout& layout, const VoiceTrainingOptions& options) {
  Stopwatch clock;
  const VoiceData data = read_voice_data(layout, options.modality);
  VoiceTrainingResult r;
  r.voice_dir = data.files.voice().dir;
  std::vector<std::string> trainable;
  for (std::size_t u = 0; u < data.names.size(); ++u)
    (data.trainable[u] ? trainable : r.untrainable).push_back(data.names[u]);
  r.held_out = held_out_names(trainable, options.hold_out, options.seed);
  std::vector<std::vector<Label>> full(data.names.size());
  std::vector<std::size_t> train_index;
  for (std::size_t u = 0; u < data.names.size(); ++u) {
    full[u] =
        full_context_labels(data.mono[u], data.context, data.files.label(data.names[u]).string());
    if (data.trainable[u] &&
        !std::binary_search(r.held_out.begin(), r.held_out.end(), data.names[u]))
      train_index.push_back(u);
  }
  if (train_index.empty())
    throw Error(data.files.dir.string() + ": no trainable utterance to train on");

  const TrainingData training =
      load_training_data(data, full, train_index, options.training.estep.threads);
  for (std::size_t u : train_index) r.training.push_back(data.names[u]);
  for (const TrainingUtterance& utt : training.utterances) r.training_frames += utt.frames.rows();
  r.default_questions = !options.questions.has_value();
  const std::vector<HtsQuestion> questions = options.questions
                                                 ? read_question_file(*options.questions)
                                                 : laughter_questions(training.contexts);
  r.questions = static_cast<int>(questions.size());
  r.seconds_loading = clock.seconds();

  clock.restart();
  TrainingOptions training_options = options.training;
  if (data.gv_without_pauses) training_options.gv_excluded_units = data.context.pause_units;
  r.voice = train_voice(training, questions, training_options);
  r.seconds_training = clock.seconds();
  if (data.modality == "audio") {
    clock.restart();
    r.eigenresidual = learn_voice_eigenresidual(data, read_audio_model(data.files.model()),
                                                train_index, options.training.estep.threads);
    r.seconds_eigenresidual = clock.seconds();
  }
  write_directory_atomically(r.voice_dir, [&](const fs::path& staging) {
    write_voice_dir({staging}, data, full, training, questions, r);
  });
  return r;
}

}  // namespace lasyn
