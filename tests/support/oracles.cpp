#include "tests/support/oracles.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <sstream>
#include <string>

#include "tests/support/command.hpp"

namespace lasyn::testing_support {
namespace {

namespace fs = std::filesystem;

bool executable(const fs::path& path) { return ::access(path.c_str(), X_OK) == 0; }

bool on_path(const std::string& program) {
  if (program.find('/') != std::string::npos) return executable(program);
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && executable(fs::path(dir) / program)) return true;
  }
  return false;
}

std::string text(const std::string& name) { return name; }
std::string text(const fs::path& path) { return path.string(); }

// "no A, B (hint)" naming the items that are not present, or "".
template <typename Item, typename Present>
std::string absent(std::initializer_list<Item> items, const std::string& hint, Present present) {
  std::string list;
  for (const Item& item : items) {
    if (!present(item)) list += (list.empty() ? "" : ", ") + text(item);
  }
  return list.empty() ? "" : "no " + list + " (" + hint + ")";
}

}  // namespace

bool oracles_required() {
  const char* value = std::getenv("LASYN_REQUIRE_ORACLES");
  return value != nullptr && std::string(value) == "1";
}

bool oracle_missing(const std::string& why) {
  if (why.empty()) return false;
  if (oracles_required()) {
    [&] { FAIL() << why << ", and LASYN_REQUIRE_ORACLES=1 forbids skipping"; }();
  } else {
    [&] { GTEST_SKIP() << why; }();
  }
  return true;
}

std::string missing_programs(std::initializer_list<std::string> programs) {
  return absent(programs, "ci/install-deps installs it", on_path);
}

std::string missing_files(std::initializer_list<fs::path> files) {
  return absent(files, "ci/install-deps installs the packages, ../shared holds the assets",
                [](const fs::path& file) { return fs::exists(file); });
}

bool shared_assets_missing(std::initializer_list<fs::path> files) {
  const std::string why = missing_files(files);
  if (why.empty()) return false;
  if (!fs::is_directory(LASYN_SHARED_DIR)) {
    [&] { GTEST_SKIP() << why << ": no " << LASYN_SHARED_DIR << " beside the clone"; }();
    return true;
  }
  return oracle_missing(why);
}

std::string missing_python_modules(std::initializer_list<std::string> modules) {
  return absent(modules, "a Python module: ci/install-deps installs it",
                [](const std::string& module) {
                  return run_command("/usr/bin/python3 -c 'import " + module + "'").exit_code == 0;
                });
}

}  // namespace lasyn::testing_support
