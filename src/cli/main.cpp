// The lasyn command line: one subcommand per pipeline stage.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "cli/corpus_command.hpp"
#include "cli/grid_command.hpp"
#include "cli/prepare_command.hpp"
#include "cli/render_command.hpp"
#include "cli/run_command.hpp"
#include "cli/stimuli_command.hpp"
#include "cli/study_command.hpp"
#include "cli/synth_command.hpp"
#include "cli/terminal_console.hpp"
#include "cli/train_command.hpp"

int main(int argc, char** argv) {
  lasyn::TerminalConsole terminal;
  lasyn::set_console(&terminal);
  CLI::App app{"lasyn: HMM-based audio-visual laughter synthesis"};
  app.set_version_flag("--version", "lasyn " LASYN_VERSION);
  app.require_subcommand(1);
  lasyn::add_corpus_command(app);
  lasyn::add_prepare_command(app);
  lasyn::add_train_command(app);
  lasyn::add_synth_command(app);
  lasyn::add_render_command(app);
  lasyn::add_stimuli_command(app);
  lasyn::add_grid_command(app);
  lasyn::add_study_command(app);
  lasyn::add_run_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version arrive here too, with code 0; any usage error exits 2, as is usual.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    // lasyn::Error already says where; other exceptions (filesystem, memory) say what.
    fmt::print(stderr, "lasyn: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
