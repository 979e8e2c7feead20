#include "report/run_report_inputs.hpp"

#include "core/error.hpp"
#include "core/files.hpp"

namespace lasyn {
namespace {

namespace fs = std::filesystem;

void require(const fs::path& path) {
  if (!fs::is_regular_file(path))
    throw Error(path.string(), "missing: the run report needs this file");
}

}  // namespace

std::string read_required_text(const fs::path& path) {
  require(path);
  return read_file(path);
}

std::optional<std::string> read_optional_text(const fs::path& path) {
  if (!fs::is_regular_file(path)) return std::nullopt;
  return read_file(path);
}

}  // namespace lasyn
