#pragma once

// A directory tree's files, to compare two runs' outputs byte for byte.
#include <filesystem>
#include <map>
#include <string>

namespace lasyn::testing_support {

// Relative path -> content of every regular file below `root`.
std::map<std::string, std::string> tree_contents(const std::filesystem::path& root);

}  // namespace lasyn::testing_support
