#include <CLI/CLI.hpp>
#include <cstdio>

#include "core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"lasyn: HMM-based audio-visual laughter synthesis"};
  app.set_version_flag("--version", "lasyn 0.1.0");
  app.require_subcommand(1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const lasyn::Error& e) {
    std::fprintf(stderr, "lasyn: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
