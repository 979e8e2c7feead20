#include "cli/study_simulate_command.hpp"

#include <cstdio>
#include <memory>

#include "analysis/study_simulation.hpp"
#include "cli/rating_model_flags.hpp"

namespace lasyn {
namespace {

struct SimulateArguments {
  std::string study, url;
  int participants = 0;
  std::uint64_t seed = 1;
  RatingModelFlags model;
};

void simulate(const SimulateArguments& a) {
  StudySimulationOptions options{a.study, a.participants, rating_model_of(a.model), a.seed, a.url};
  const StudySimulationResult result = simulate_study(options);
  std::fputs(format_study_simulation_summary(options, result).c_str(), stdout);
}

}  // namespace

void add_study_simulate_command(CLI::App& study) {
  auto args = std::make_shared<SimulateArguments>();
  CLI::App* command = study.add_subcommand(
      "simulate",
      "Add synthetic participants to a study, rating with known effects (to test an analysis)");
  command->add_option("--study", args->study, "Study directory (lasyn study init)")->required();
  command->add_option("--participants", args->participants, "How many participants to add")
      ->required();
  command->add_option("--url", args->url,
                      "A running lasyn study serve of the study to go through, e.g. "
                      "http://127.0.0.1:8080 (default: the study's database, in this process)");
  command->add_option("--seed", args->seed, "Seed of the ratings and answers")
      ->capture_default_str();
  add_rating_model_flags(*command, args->model);
  command->callback([args] { simulate(*args); });
}

}  // namespace lasyn
