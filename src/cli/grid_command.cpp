#include "cli/grid_command.hpp"

#include <cstdio>
#include <memory>
#include <string>

#include "stimuli/comparison_grid.hpp"

namespace lasyn {
namespace {

struct GridArguments {
  GridOptions options;
  std::string stimuli, audio = "C1";
};

void run(GridArguments& a) {
  a.options.audio = parse_grid_audio(a.audio);
  WorkLayout layout;
  layout.stimuli = a.stimuli;
  const GridResult result = make_comparison_grid(layout, a.options);
  std::fputs(format_grid_summary(result).c_str(), stdout);
}

}  // namespace

void add_grid_command(CLI::App& app) {
  auto args = std::make_shared<GridArguments>();
  GridOptions& options = args->options;
  CLI::App* grid = app.add_subcommand(
      "grid",
      "Show one laugh's four stimuli (C1..C4) as a labelled 2x2 grid video and a "
      "contact sheet");
  grid->add_option("--stimuli", args->stimuli, "Stimuli directory holding C1/ .. C4/")->required();
  grid->add_option("--utterance", options.utterance, "The laugh: STIM/Cn/NAME.mp4")->required();
  grid->add_option("--out", options.out, "Grid video to write (MP4)")->required();
  grid->add_option("--audio", args->audio,
                   "Sound of the grid: one condition's track, or 'turns' (the grid four times, "
                   "with C1's to C4's sound in turn)")
      ->check(CLI::IsMember({"C1", "C2", "C3", "C4", "turns"}))
      ->capture_default_str();
  grid->add_option("--sheet", options.sheet,
                   "Contact sheet to write (PNG; default: OUT with .png)");
  grid->add_option("--sheet-frames", options.sheet_frames, "Frames per condition on the sheet")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  grid->callback([args] { run(*args); });
}

}  // namespace lasyn
