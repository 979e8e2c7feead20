#pragma once

// The one way tests run another program: a shell command line, its standard output and
// standard error captured apart (binary-safe), and how it ended.
#include <filesystem>
#include <string>
#include <vector>

namespace lasyn::testing_support {

struct CommandResult {
  int exit_code = -1;  // the shell's exit status; -1 when a signal ended it
  std::string out, err;
};

// Runs `command` with /bin/sh -c, reading both of its outputs to their end.
CommandResult run_command(const std::string& command);

// Runs `command`, which must succeed, and returns its standard output; a non-zero exit throws
// std::runtime_error naming the command, its status and what it said.
std::string run_checked(const std::string& command);

// Writes `script` to `file` and runs it with /usr/bin/python3, Debian's interpreter, whose
// modules (numpy, scipy, pandas, statsmodels, ...) ci/install-deps installs, on `arguments`.
CommandResult run_python_script(const std::filesystem::path& file, const std::string& script,
                                const std::vector<std::filesystem::path>& arguments);

// `text` as one single-quoted shell word.
std::string shell_quoted(const std::string& text);

}  // namespace lasyn::testing_support
