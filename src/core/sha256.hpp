#pragma once

// SHA-256 (FIPS 180-4), the content hash of lasyn's manifests: `sha256sum` on any machine
// checks a stimulus against its manifest row.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace lasyn {

class Sha256 {
 public:
  Sha256();
  void update(std::string_view bytes);
  // The digest as 64 lowercase hex digits; the hash may not be updated afterwards.
  std::string hex_digest();

 private:
  void compress(const std::uint8_t* block);
  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> block_{};
  std::size_t block_used_ = 0;
  std::uint64_t length_ = 0;  // bytes
};

std::string sha256_hex(std::string_view bytes);
// Reads the file in pieces. Throws Error naming it when it cannot be read.
std::string sha256_file(const std::filesystem::path& path);

}  // namespace lasyn
