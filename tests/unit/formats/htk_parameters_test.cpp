#include "formats/htk_parameters.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "core/error.hpp"
#include "core/files.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::ScratchDir;

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string bytes(std::initializer_list<unsigned> values) {
  std::string out;
  for (unsigned v : values) out.push_back(static_cast<char>(v));
  return out;
}

// Two frames of two floats, 5 ms period, kind USER, written out by hand:
//   nSamples 2, sampPeriod 50000 = 0x0000C350, sampSize 8, parmKind 9;
//   1.0f = 0x3F800000 (exponent 127), -2.5f = -1.25 * 2^1 = 0xC0200000,
//   -1e10f = -(1 + 1377017 / 2^23) * 2^33 = 0xD01502F9 (exponent 160 = 0xA0; HTS's unvoiced
//   log F0), 0.5f = 0x3F000000 (exponent 126).
const std::string kLittle = bytes({0x02, 0x00, 0x00, 0x00, 0x50, 0xC3, 0x00, 0x00,    // header
                                   0x08, 0x00, 0x09, 0x00,                            //
                                   0x00, 0x00, 0x80, 0x3F, 0x00, 0x00, 0x20, 0xC0,    // frame 0
                                   0xF9, 0x02, 0x15, 0xD0, 0x00, 0x00, 0x00, 0x3F});  // frame 1
const std::string kBig = bytes({0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0xC3, 0x50,       // header
                                0x00, 0x08, 0x00, 0x09,                               //
                                0x3F, 0x80, 0x00, 0x00, 0xC0, 0x20, 0x00, 0x00,       // frame 0
                                0xD0, 0x15, 0x02, 0xF9, 0x3F, 0x00, 0x00, 0x00});     // frame 1

HtkParameters tiny() {
  HtkParameters p;
  p.sample_period = 50000;
  p.parm_kind = kHtkUser;
  p.dimension = 2;
  p.data = {1.0f, -2.5f, -1e10f, 0.5f};
  return p;
}

std::string parse_error(const std::string& input, std::optional<ByteOrder> order = std::nullopt) {
  try {
    parse_htk_parameters(input, "t.cmp", order);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

void put_u16_le(std::string& s, std::size_t offset, unsigned value) {
  s[offset] = static_cast<char>(value & 0xff);
  s[offset + 1] = static_cast<char>(value >> 8);
}

TEST(HtkParameters, WritesHandComputedBytesInBothOrders) {
  EXPECT_EQ(format_htk_parameters(tiny(), ByteOrder::Little), kLittle);
  EXPECT_EQ(format_htk_parameters(tiny(), ByteOrder::Big), kBig);
  EXPECT_EQ(format_htk_parameters(tiny()), kLittle);  // the HTS demo's natural order on x86
}

TEST(HtkParameters, ReadsHandComputedBytesInBothOrders) {
  for (const std::string* input : {&kLittle, &kBig}) {
    const HtkParameters p = parse_htk_parameters(*input, "t.cmp");
    EXPECT_EQ(p.sample_period, 50000);
    EXPECT_EQ(p.parm_kind, 9);
    EXPECT_EQ(p.dimension, 2);
    EXPECT_EQ(p.frames(), 2u);
    EXPECT_THAT(p.data, ::testing::ElementsAre(1.0f, -2.5f, -1e10f, 0.5f));
  }
}

TEST(HtkParameters, ExplicitOrderMustMatchTheHeader) {
  EXPECT_EQ(parse_htk_parameters(kBig, "t.cmp", ByteOrder::Big), tiny());
  EXPECT_EQ(parse_error(kBig, ByteOrder::Little),
            "t.cmp: byte 0: the header (little-endian: 33554432 frames of 2048 bytes) does not "
            "match the file's 16 data bytes");
}

TEST(HtkParameters, RoundTripsAnyShapeInBothOrders) {
  HtkParameters p;
  p.sample_period = 100000;
  p.parm_kind = kHtkUser | 0x40;  // _E: layout is unaffected
  p.dimension = 3;
  for (int i = 0; i < 21; ++i) p.data.push_back(static_cast<float>(i) * 0.37f - 2.0f);
  p.data[5] = std::numeric_limits<float>::denorm_min();
  p.data[6] = -std::numeric_limits<float>::max();
  for (ByteOrder order : {ByteOrder::Little, ByteOrder::Big}) {
    EXPECT_EQ(parse_htk_parameters(format_htk_parameters(p, order), "t.cmp"), p);
    EXPECT_EQ(parse_htk_parameters(format_htk_parameters(p, order), "t.cmp", order), p);
  }
}

TEST(HtkParameters, DetectsOrderFromSize) {
  // 1 frame of 4 bytes reads as 16777216 frames of 1024 bytes big-endian; only little fits.
  const std::string little = bytes({1, 0, 0, 0, 0x50, 0xC3, 0, 0, 4, 0, 9, 0, 0, 0, 0x80, 0x3F});
  EXPECT_EQ(parse_htk_parameters(little, "t.cmp").data, std::vector<float>{1.0f});
  const std::string big = bytes({0, 0, 0, 1, 0, 0, 0xC3, 0x50, 0, 4, 0, 9, 0x3F, 0x80, 0, 0});
  EXPECT_EQ(parse_htk_parameters(big, "t.cmp").data, std::vector<float>{1.0f});
}

// nSamples bytes 00 01 00 00 are 256 little-endian and 65536 big-endian; sampSize bytes 00 04
// are 1024 and 4. Both orders promise 262144 data bytes, so only the rest of the header decides.
std::string fits_both_orders(unsigned period_last_byte, unsigned kind0, unsigned kind1) {
  std::string input = bytes({0, 1, 0, 0, 0x50, 0xC3, 0, period_last_byte, 0, 4, kind0, kind1});
  input.resize(12 + 262144, '\0');
  return input;
}

TEST(HtkParameters, PrefersTheValidOrderWhenBothFit) {
  // Kind bytes 09 00: little-endian USER; big-endian 0x0900, base kind WAVEFORM.
  const HtkParameters little = parse_htk_parameters(fits_both_orders(0, 9, 0), "t.cmp");
  EXPECT_EQ(little.dimension, 256);
  EXPECT_EQ(little.frames(), 256u);
  EXPECT_EQ(little.sample_period, 50000);
  const HtkParameters big = parse_htk_parameters(fits_both_orders(0, 0, 9), "t.cmp");
  EXPECT_EQ(big.dimension, 1);
  EXPECT_EQ(big.frames(), 65536u);
  EXPECT_EQ(big.sample_period, 0x50C30000);
  // Neither valid: little-endian first, whose period 0x8000C350 is negative.
  EXPECT_EQ(parse_error(fits_both_orders(0x80, 0, 0)),
            "t.cmp: byte 4: sample period -2147433648 is not positive");
}

TEST(HtkParameters, RejectsShortFiles) {
  EXPECT_EQ(parse_error(""), "t.cmp: byte 0: file ends inside the 12-byte HTK header (0 bytes)");
  EXPECT_EQ(parse_error(kLittle.substr(0, 11)),
            "t.cmp: byte 11: file ends inside the 12-byte HTK header (11 bytes)");
}

TEST(HtkParameters, RejectsSizeInconsistentInBothOrders) {
  EXPECT_EQ(parse_error(kLittle.substr(0, 27)),
            "t.cmp: byte 0: the header matches the file's 15 data bytes in neither byte order "
            "(little-endian: 2 frames of 8 bytes; big-endian: 33554432 frames of 2048 bytes)");
  EXPECT_THAT(parse_error(kLittle + "x"), HasSubstr("matches the file's 17 data bytes in neither"));
}

TEST(HtkParameters, RejectsSampleSizesThatAreNotWholeFloats) {
  std::string input = kLittle;
  put_u16_le(input, 0, 4);  // 4 frames of 4 bytes
  put_u16_le(input, 8, 4);
  EXPECT_EQ(parse_htk_parameters(input, "t.cmp").dimension, 1);
  put_u16_le(input, 0, 8);  // 8 frames of 2 bytes
  put_u16_le(input, 8, 2);
  put_u16_le(input, 10, 9);
  EXPECT_EQ(parse_error(input),
            "t.cmp: byte 8: sample size 2 is not a positive multiple of 4 bytes (float32 values)");
  // -1 frames of -16 bytes fits the size arithmetically but is no file at all.
  put_u16_le(input, 0, 0xffff);
  put_u16_le(input, 2, 0xffff);
  put_u16_le(input, 8, 0x10000 - 16);
  EXPECT_THAT(parse_error(input, ByteOrder::Little), HasSubstr("byte 8: sample size -16 is not"));
}

TEST(HtkParameters, RejectsNonPositiveSamplePeriods) {
  std::string input = kLittle;
  put_u16_le(input, 4, 0);
  EXPECT_EQ(parse_error(input), "t.cmp: byte 4: sample period 0 is not positive");
  input[7] = static_cast<char>(0x80);  // 0x80000000
  EXPECT_EQ(parse_error(input), "t.cmp: byte 4: sample period -2147483648 is not positive");
}

TEST(HtkParameters, RejectsCompressedAndCrcFiles) {
  std::string input = kLittle;
  put_u16_le(input, 10, 9 | 0x400);
  EXPECT_EQ(parse_error(input),
            "t.cmp: byte 10: compressed parameters (_C qualifier) are not supported");
  put_u16_le(input, 10, 9 | 0x1000);
  EXPECT_EQ(parse_error(input),
            "t.cmp: byte 10: CRC-checked parameters (_K qualifier) are not supported");
}

TEST(HtkParameters, RejectsIntegerBaseKinds) {
  std::string input = kLittle;
  for (unsigned kind : {0u, 5u, 10u, 0x40u | 0u}) {
    put_u16_le(input, 10, kind);
    EXPECT_THAT(parse_error(input), HasSubstr("byte 10: parameter kind " + std::to_string(kind) +
                                              " holds 16-bit integers, not float vectors"));
  }
  put_u16_le(input, 10, 6);  // MFCC
  EXPECT_EQ(parse_htk_parameters(input, "t.cmp").parm_kind, 6);
}

TEST(HtkParameters, RejectsFilesWithoutFrames) {
  const std::string empty = bytes({0, 0, 0, 0, 0x50, 0xC3, 0, 0, 8, 0, 9, 0});
  EXPECT_EQ(parse_error(empty),
            "t.cmp: byte 0: no frames: an empty parameter file is useless for training");
}

TEST(HtkParameters, RejectsNanAndInfinityButNotHtsUnvoicedMarker) {
  std::string input = kLittle;
  input[24 + 3] = 0x7F;  // frame 1 value 1 = 0x7F000000 = 2^127: finite
  input[24 + 2] = 0;
  EXPECT_NO_THROW(parse_htk_parameters(input, "t.cmp"));
  input[24 + 2] = static_cast<char>(0x80);  // 0x7F800000 = +inf
  EXPECT_EQ(parse_error(input), "t.cmp: byte 24: frame 1, value 1 is infinite");
  input[24 + 2] = static_cast<char>(0xC0);  // 0x7FC00000 = quiet NaN
  EXPECT_EQ(parse_error(input), "t.cmp: byte 24: frame 1, value 1 is NaN");
  const std::string big_nan = kBig.substr(0, 16) + bytes({0xFF, 0x80, 0, 0}) + kBig.substr(20);
  EXPECT_EQ(parse_error(big_nan), "t.cmp: byte 16: frame 0, value 1 is infinite");
}

TEST(HtkParameters, FormatRejectsWhatCannotBeReadBack) {
  auto message = [](const HtkParameters& p) {
    try {
      format_htk_parameters(p);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  HtkParameters p = tiny();
  p.dimension = 0;
  EXPECT_EQ(message(p), "HTK parameters: dimension 0 is not in 1..8191");
  p.dimension = 8192;
  EXPECT_EQ(message(p), "HTK parameters: dimension 8192 is not in 1..8191");
  p.dimension = 3;
  EXPECT_EQ(message(p), "HTK parameters: 4 values do not make whole frames of 3");
  p = tiny();
  p.data.clear();
  EXPECT_EQ(message(p),
            "HTK parameters: no frames: an empty parameter file is useless for training");
  p = tiny();
  p.sample_period = 0;
  EXPECT_EQ(message(p), "HTK parameters: sample period 0 is not positive");
  p = tiny();
  p.parm_kind = kHtkUser | kHtkCompressed;
  EXPECT_THAT(message(p), HasSubstr("compressed parameters"));
  p = tiny();
  p.data[3] = std::nanf("");
  EXPECT_EQ(message(p), "HTK parameters: value 3 is not finite");
}

class HtkParameterFiles : public ::testing::Test {
 protected:
  ScratchDir dir_{"htk_parameters"};
};

TEST_F(HtkParameterFiles, WriteThenReadRoundTrips) {
  const auto path = dir_ / "cmp" / "a.cmp";
  write_htk_parameters(path, tiny(), ByteOrder::Big);
  EXPECT_EQ(read_file(path), kBig);
  EXPECT_EQ(read_htk_parameters(path), tiny());
  write_htk_parameters(path, tiny());
  EXPECT_EQ(read_file(path), kLittle);
  EXPECT_EQ(read_htk_parameters(path, ByteOrder::Little), tiny());
}

TEST_F(HtkParameterFiles, ErrorsNameThePath) {
  const auto path = dir_ / "short.cmp";
  write_file(path, "abc");
  try {
    read_htk_parameters(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), StartsWith(path.string() + ": byte 3: file ends inside"));
  }
  HtkParameters bad = tiny();
  bad.dimension = 5;
  EXPECT_THROW(write_htk_parameters(dir_ / "bad.cmp", bad), Error);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "bad.cmp"));
}

}  // namespace
}  // namespace lasyn
