#pragma once

// Expensive test inputs made once per build and shared by the test processes.
#include <filesystem>
#include <functional>
#include <string>

namespace lasyn::testing_support {

// A directory of expensive test inputs (a trained corpus, a whole run), made by `make` once per
// build of lasyn and shared by the test processes ctest runs, in parallel: a lock serialises
// the making, and a new lasyn binary makes it again. Tests only read it.
std::filesystem::path shared_fixture(const std::string& name,
                                     const std::function<void(const std::filesystem::path&)>& make);

}  // namespace lasyn::testing_support
