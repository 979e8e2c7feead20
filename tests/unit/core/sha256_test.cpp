// SHA-256 against coreutils' sha256sum, an independent implementation.
#include "core/sha256.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "core/files.hpp"
#include "core/rng.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
namespace fs = std::filesystem;
using testing_support::missing_programs;
using testing_support::oracle_missing;
using testing_support::run_checked;
using testing_support::ScratchDir;
using testing_support::shell_quoted;

// The hex digest sha256sum prints before the file name.
std::string sha256sum(const fs::path& file) {
  return run_checked("sha256sum " + shell_quoted(file.string())).substr(0, 64);
}

TEST(Sha256, KnownDigests) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256, AgreesWithSha256sumAcrossBlockBoundariesAndPieces) {
  if (oracle_missing(missing_programs({"sha256sum"}))) return;
  const ScratchDir dir("sha256");
  Rng rng(7);
  for (std::size_t size : {1u, 55u, 56u, 63u, 64u, 65u, 119u, 120u, 1000u, (1u << 20) + 3}) {
    std::string bytes(size, '\0');
    for (char& c : bytes) c = static_cast<char>(rng.integer(0, 255));
    const fs::path file = dir / ("data" + std::to_string(size));
    write_file(file, bytes);
    const std::string expected = sha256sum(file);
    ASSERT_EQ(expected.size(), 64u);
    EXPECT_EQ(sha256_hex(bytes), expected) << size << " bytes";
    EXPECT_EQ(sha256_file(file), expected) << size << " bytes";
    Sha256 pieces;  // uneven pieces, so that blocks fill across update() calls
    for (std::size_t at = 0; at < size; at += 37)
      pieces.update(std::string_view(bytes).substr(at, 37));
    EXPECT_EQ(pieces.hex_digest(), expected) << size << " bytes";
  }
  EXPECT_THAT([&] { sha256_file(dir / "absent"); },
              testing::ThrowsMessage<Error>(testing::HasSubstr("absent: cannot open")));
}

}  // namespace
}  // namespace lasyn
