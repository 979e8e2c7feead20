#include "cli/train_command.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "cli/threads_flag.hpp"
#include "train/voice_training.hpp"

namespace lasyn {
namespace {

struct TrainArguments {
  std::string work, questions;
  int iterations = 5;
  VoiceTrainingOptions options;
};

void run_train(const TrainArguments& a) {
  VoiceTrainingOptions options = a.options;
  if (!a.questions.empty()) options.questions = a.questions;
  options.training.monophone_iterations = options.training.clustered_iterations = a.iterations;
  options.training.progress = [](const std::string& line) { fmt::print(stderr, "{}\n", line); };
  std::fputs(format_voice_training_summary(train_modality(WorkLayout::of_work({}, a.work), options))
                 .c_str(),
             stdout);
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto args = std::make_shared<TrainArguments>();
  TrainingOptions& t = args->options.training;
  CLI::App* train = app.add_subcommand("train", "Train a modality's HSMM voice (HTS recipe)");
  train->add_option("--work", args->work, "Work directory written by lasyn prepare")->required();
  train->add_option("--modality", args->options.modality, "visual or audio")
      ->capture_default_str()
      ->check(CLI::IsMember({"visual", "audio"}));
  train->add_option("--questions", args->questions,
                    "Question file (HHEd QS lines); default: the laughter question set");
  train
      ->add_option("--hold-out", args->options.hold_out,
                   "Fraction of the trainable utterances left out of training, for scoring")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.9));
  train->add_option("--seed", args->options.seed, "Seed of the held-out split")
      ->capture_default_str();
  train
      ->add_option("--iterations", args->iterations,
                   "EM iterations of the monophones, and again of the clustered models")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  train
      ->add_option("--mdl-factor", t.mdl_factor, "MDL penalty factor (HHEd -m): > 1, smaller trees")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 100.0));
  train->add_option("--min-occupancy", t.min_leaf_occupancy, "Least frames a state tree leaf pools")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e9));
  train
      ->add_option("--boundary-margin", t.estep.boundary_margin,
                   "Frames a label boundary may move in embedded training")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000));
  add_threads_option(*train, t.estep.threads);
  train->callback([args] { run_train(*args); });
}

}  // namespace lasyn
