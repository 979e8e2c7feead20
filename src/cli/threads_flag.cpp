#include "cli/threads_flag.hpp"

namespace lasyn {

CLI::Option* add_threads_option(CLI::App& command, unsigned& threads) {
  return command.add_option("--threads", threads, "Worker threads (0: one per core)")
      ->capture_default_str();
}

}  // namespace lasyn
