#pragma once

// Files of raw native-endian float32 values, no header: what SPTK's tools and hts_engine's -om
// and -of switches read and write.
#include <filesystem>
#include <vector>

namespace lasyn::testing_support {

std::vector<float> read_float32(const std::filesystem::path& path);
std::vector<double> read_float32_as_double(const std::filesystem::path& path);
void write_float32(const std::filesystem::path& path, const std::vector<float>& values);

}  // namespace lasyn::testing_support
