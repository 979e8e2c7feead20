// .npy: whatever parse_npy accepts (any version, byte order or layout), format_npy must write
// and parse_npy must read back with the same shape and the same bits.
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "formats/npy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  Eigen::MatrixXd matrix;
  try {
    matrix = lasyn::parse_npy(bytes, "fuzz.npy");
  } catch (const lasyn::Error&) {
    return 0;
  }
  const Eigen::MatrixXd back = lasyn::parse_npy(lasyn::format_npy(matrix), "formatted.npy");
  if (back.rows() != matrix.rows() || back.cols() != matrix.cols()) std::abort();
  for (Eigen::Index i = 0; i < matrix.size(); ++i) {
    if (std::bit_cast<std::uint64_t>(back.data()[i]) !=
        std::bit_cast<std::uint64_t>(matrix.data()[i])) {
      std::abort();
    }
  }
  return 0;
}
