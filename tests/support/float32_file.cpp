#include "tests/support/float32_file.hpp"

#include <cstring>
#include <string>

#include "core/files.hpp"

namespace lasyn::testing_support {

std::vector<float> read_float32(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  std::vector<float> values(bytes.size() / sizeof(float));
  std::memcpy(values.data(), bytes.data(), values.size() * sizeof(float));
  return values;
}

std::vector<double> read_float32_as_double(const std::filesystem::path& path) {
  const std::vector<float> values = read_float32(path);
  return {values.begin(), values.end()};
}

void write_float32(const std::filesystem::path& path, const std::vector<float>& values) {
  std::string bytes(values.size() * sizeof(float), '\0');
  std::memcpy(bytes.data(), values.data(), bytes.size());
  write_file(path, bytes);
}

}  // namespace lasyn::testing_support
