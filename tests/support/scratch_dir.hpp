#pragma once

// A test's scratch directory.
#include <filesystem>
#include <string>

namespace lasyn::testing_support {

namespace fs = std::filesystem;

// A fresh, empty directory under the system's temporary directory, removed with everything in
// it when the object goes, however the test ends. ctest runs tests in parallel processes, so
// the name carries the process id, and a count keeps two directories of one process apart.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& child) const { return path_ / child; }
  std::size_t entries() const;  // files and directories directly inside

 private:
  fs::path path_;
};

}  // namespace lasyn::testing_support
