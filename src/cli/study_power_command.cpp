#include "cli/study_power_command.hpp"

#include <cstdio>
#include <memory>

#include "analysis/power_analysis.hpp"
#include "cli/rating_model_flags.hpp"
#include "cli/threads_flag.hpp"
#include "core/error.hpp"
#include "core/files.hpp"
#include "core/parallel.hpp"

namespace lasyn {
namespace {

struct PowerArguments {
  std::string design, stimuli, participants, out;
  int laughs = 0;
  PowerOptions options;
  RatingModelFlags model;
  unsigned threads = 0;
};

void power(PowerArguments& a) {
  PowerOptions& options = a.options;
  if (!a.design.empty()) options.design = parse_study_design(read_file(a.design), a.design);
  if (a.stimuli.empty() == (a.laughs == 0))
    throw Error("lasyn study power: give either --stimuli or --laughs");
  options.videos = a.stimuli.empty() ? planned_pool(a.laughs, options.design)
                                     : power_pool(a.stimuli, options.design);
  options.participants = parse_participant_counts(a.participants);
  options.model = rating_model_of(a.model);
  const ThreadLimit limit(a.threads);
  const PowerResult result = run_power_analysis(options);
  const std::filesystem::path out(a.out);
  write_file(out / "power.csv", power_csv(result));
  write_file(out / "power.svg", power_svg(result));
  std::fputs(format_power_summary(result).c_str(), stdout);
  std::printf("wrote %s and %s\n", (out / "power.csv").c_str(), (out / "power.svg").c_str());
}

}  // namespace

void add_study_power_command(CLI::App& study) {
  auto args = std::make_shared<PowerArguments>();
  CLI::App* command = study.add_subcommand(
      "power", "How many participants a design needs: the power of its tests, by simulation");
  command->add_option("--design", args->design, "Design file (default: the paper's)");
  command->add_option("--stimuli", args->stimuli, "Stimuli directory (lasyn stimuli --out)");
  command->add_option("--laughs", args->laughs,
                      "Or, before any video exists, this many laughs x C1..C4 (the paper: 190)");
  command
      ->add_option("--participants", args->participants,
                   "Participant counts: N, N1,N2,... or FROM:TO:STEP, e.g. 10:100:10")
      ->required();
  command->add_option("--out", args->out, "Directory for power.csv and power.svg")->required();
  command->add_option("--replicates", args->options.replicates, "Simulated studies per count")
      ->capture_default_str();
  command
      ->add_option("--confidence", args->options.confidence,
                   "Family-wise confidence of each question's pairwise tests")
      ->capture_default_str();
  command->add_option("--seed", args->options.seed, "Seed of the simulation")
      ->capture_default_str();
  add_rating_model_flags(*command, args->model);
  add_threads_option(*command, args->threads);
  command->callback([args] { power(*args); });
}

}  // namespace lasyn
