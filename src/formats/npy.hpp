#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>

namespace lasyn {

// NumPy's .npy format (version 1.0) for 2-D float64 arrays, so that a dump can be checked with
// `numpy.load` or any tool that reads it. lasyn writes '<f8' (little-endian doubles), C order,
// shape (rows, columns), with the header padded so the data starts on a 64-byte boundary.
std::string format_npy(const Eigen::MatrixXd& matrix);
void write_npy(const std::filesystem::path& path, const Eigen::MatrixXd& matrix);  // atomic

// Reads what format_npy writes, and also versions 2.0/3.0 headers, '>f8', Fortran order and
// 1-D arrays (as one column). Throws Error naming the file and byte for anything else.
Eigen::MatrixXd parse_npy(std::string_view bytes, const std::string& file);
Eigen::MatrixXd read_npy(const std::filesystem::path& path);

}  // namespace lasyn
