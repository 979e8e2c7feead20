#include "tests/support/lasyn_program.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

namespace lasyn::testing_support {

const std::filesystem::path& lasyn_binary() {
  static const std::filesystem::path binary = LASYN_BINARY;
  return binary;
}

const std::filesystem::path& lasyn_source_dir() {
  static const std::filesystem::path source = LASYN_SOURCE_DIR;
  return source;
}

std::string lasyn_command(const std::string& arguments) {
  return lasyn_binary().string() + " " + arguments;
}

void expect_one_line_error(const CommandResult& r, const std::string& message) {
  EXPECT_EQ(r.exit_code, 1);
  const std::size_t start = r.err.rfind("lasyn: error: ");
  ASSERT_NE(start, std::string::npos) << r.err;
  EXPECT_TRUE(start == 0 || r.err[start - 1] == '\n') << r.err;
  const std::string line = r.err.substr(start);
  EXPECT_THAT(line, ::testing::HasSubstr(message));
  EXPECT_EQ(std::count(line.begin(), line.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.find("lasyn: error: "), start) << "more than one error line: " << r.err;
}

}  // namespace lasyn::testing_support
