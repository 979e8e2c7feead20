#pragma once

// The lasyn program that the integration tests run, built in the same tree as they are, and the
// source tree it was built from.
#include <filesystem>
#include <string>

#include "tests/support/command.hpp"

namespace lasyn::testing_support {

const std::filesystem::path& lasyn_binary();

// The top of the source tree, for the scripts (ci/) and data (scenes/) the tests use.
const std::filesystem::path& lasyn_source_dir();

// The shell command line running lasyn with `arguments`.
std::string lasyn_command(const std::string& arguments);

// The run failed with exit status 1 and one error line, the last line on stderr (progress and
// warning lines may precede it), holding `message`.
void expect_one_line_error(const CommandResult& r, const std::string& message);

}  // namespace lasyn::testing_support
