#include "tests/support/run_quick_fixture.hpp"

#include <stdexcept>

#include "core/files.hpp"
#include "tests/support/command.hpp"
#include "tests/support/lasyn_program.hpp"
#include "tests/support/shared_fixture.hpp"

namespace lasyn::testing_support {

const std::filesystem::path& run_quick_fixture() {
  static const std::filesystem::path dir =
      shared_fixture("run-quick", [](const std::filesystem::path& d) {
        const CommandResult r = run_command(lasyn_command(
            "run --quick --study --simulated-participants 12 --out " + (d / "out").string()));
        if (r.exit_code != 0) throw std::runtime_error("lasyn run --quick failed: " + r.err);
        write_file(d / "run.out", r.out);
      });
  return dir;
}

}  // namespace lasyn::testing_support
