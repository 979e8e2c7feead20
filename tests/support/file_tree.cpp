#include "tests/support/file_tree.hpp"

#include "core/files.hpp"

namespace lasyn::testing_support {

std::map<std::string, std::string> tree_contents(const std::filesystem::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.is_regular_file())
      files[std::filesystem::relative(entry.path(), root).string()] = read_file(entry.path());
  }
  return files;
}

}  // namespace lasyn::testing_support
