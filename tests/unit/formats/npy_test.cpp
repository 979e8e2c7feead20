#include "formats/npy.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>

#include "core/error.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::ScratchDir;

using ::testing::HasSubstr;

// An .npy file with a hand-written header dict (no padding) and raw data bytes.
std::string npy(const std::string& dict, const std::string& data, int major = 1) {
  std::string out = "\x93NUMPY";
  out.push_back(static_cast<char>(major));
  out.push_back('\0');
  const std::size_t length_bytes = major == 1 ? 2 : 4;
  for (std::size_t i = 0; i < length_bytes; ++i) {
    out.push_back(static_cast<char>(dict.size() >> (8 * i) & 0xff));
  }
  return out + dict + data;
}

// The 8 bytes of a double, little- or big-endian, spelled out independently of the host.
std::string double_bytes(double value, bool big_endian = false) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  std::string out(8, '\0');
  for (int i = 0; i < 8; ++i) out[big_endian ? 7 - i : i] = static_cast<char>(bits >> (8 * i));
  return out;
}

std::string parse_error(const std::string& input) {
  try {
    parse_npy(input, "t.npy");
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

void expect_same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  ASSERT_EQ(a.rows(), b.rows());
  ASSERT_EQ(a.cols(), b.cols());
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.data()[i]), std::bit_cast<std::uint64_t>(b.data()[i]))
        << "element " << i;
  }
}

TEST(Npy, RoundTripsBitExactIncludingSpecialValues) {
  Eigen::MatrixXd m(3, 4);
  m << -0.0, std::numeric_limits<double>::denorm_min(), 1e300, -1e-300,  //
      M_PI, 1.0 / 3.0, std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
      std::numeric_limits<double>::infinity(), std::nan("0x5"), -2.5, 0.0;
  expect_same_bits(parse_npy(format_npy(m), "t.npy"), m);
}

TEST(Npy, WritesAlignedVersion1HeaderAndRowMajorLittleEndianData) {
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  const std::string bytes = format_npy(m);
  // 10 prelude bytes + 59 dict bytes + newline = 70, padded to 128.
  const std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }";
  const std::string expected_header =
      std::string("\x93NUMPY\x01\x00\x76\x00", 10) + dict + std::string(58, ' ') + "\n";
  ASSERT_EQ(bytes.size(), 128u + 6 * 8);
  EXPECT_EQ(bytes.substr(0, 128), expected_header);
  // 1.0 is 0x3FF0000000000000; C order puts (0, 1) = 2 next and (1, 0) = 4 fourth.
  EXPECT_EQ(bytes.substr(128, 8), std::string("\0\0\0\0\0\0\xF0\x3F", 8));
  EXPECT_EQ(bytes.substr(136, 8), double_bytes(2.0));
  EXPECT_EQ(bytes.substr(128 + 3 * 8, 8), double_bytes(4.0));
}

TEST(Npy, HeaderAlwaysEndsOnA64ByteBoundary) {
  for (const auto& [rows, cols] : {std::pair{0, 0}, {1, 1}, {7, 99}, {100000, 0}, {12, 123456}}) {
    const std::string bytes = format_npy(Eigen::MatrixXd::Zero(rows, cols));
    const std::size_t header_length =
        static_cast<unsigned char>(bytes[8]) | static_cast<unsigned char>(bytes[9]) << 8;
    EXPECT_EQ((10 + header_length) % 64, 0u) << rows << "x" << cols;
    EXPECT_EQ(bytes[10 + header_length - 1], '\n');
    EXPECT_EQ(bytes.size(), 10 + header_length + static_cast<std::size_t>(rows) * cols * 8);
    const Eigen::MatrixXd back = parse_npy(bytes, "t.npy");
    EXPECT_EQ(back.rows(), rows);
    EXPECT_EQ(back.cols(), cols);
  }
}

TEST(Npy, ReadsOtherVersionsOrdersAndLayouts) {
  const std::string values = double_bytes(1.5) + double_bytes(-2) + double_bytes(3.25) +
                             double_bytes(8) + double_bytes(0.125) + double_bytes(-7);
  // Keys in another order, double quotes, no trailing comma, newlines: still a Python dict.
  const Eigen::MatrixXd c_order = parse_npy(
      npy("{\"shape\":(2,3),\n 'descr' : '<f8', 'fortran_order':False}\n", values, 2), "t.npy");
  Eigen::MatrixXd expected(2, 3);
  expected << 1.5, -2, 3.25, 8, 0.125, -7;
  expect_same_bits(c_order, expected);

  const Eigen::MatrixXd fortran = parse_npy(
      npy("{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }", values, 3), "t.npy");
  Eigen::MatrixXd expected_fortran(2, 3);
  expected_fortran << 1.5, 3.25, 0.125, -2, 8, -7;
  expect_same_bits(fortran, expected_fortran);

  std::string big;
  for (double v : {1.5, -2.0, 3.25}) big += double_bytes(v, true);
  const Eigen::MatrixXd column =
      parse_npy(npy("{'descr': '>f8', 'fortran_order': False, 'shape': (3,), }", big), "t.npy");
  expect_same_bits(column, Eigen::Vector3d(1.5, -2, 3.25));
}

TEST(Npy, ReadsAndWritesFiles) {
  const ScratchDir dir("npy");
  const auto path = dir / "m.npy";
  const Eigen::MatrixXd m = Eigen::MatrixXd::Constant(4, 2, 0.1);
  write_npy(path, m);
  expect_same_bits(read_npy(path), m);
  std::filesystem::remove(path);
  EXPECT_THAT([&] { read_npy(path); }, ::testing::Throws<Error>());
}

const std::string kDict = "{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }";

// The byte of `needle` in the header of npy(dict), which starts after the 10-byte prelude.
std::string at(const std::string& dict, const std::string& needle) {
  return "t.npy: byte " + std::to_string(10 + dict.find(needle)) + ": ";
}

std::string with(const std::string& from, const std::string& to) {
  std::string dict = kDict;
  dict.replace(dict.find(from), from.size(), to);
  return dict;
}

TEST(Npy, RejectsBrokenPreludes) {
  const std::string good = npy(kDict, double_bytes(1) + double_bytes(2));
  EXPECT_EQ(parse_npy(good, "t.npy").rows(), 2);
  EXPECT_EQ(parse_error(""), "t.npy: byte 0: not an .npy file (no \\x93NUMPY magic)");
  EXPECT_EQ(parse_error("\x93NUMPZ\x01"), "t.npy: byte 0: not an .npy file (no \\x93NUMPY magic)");
  EXPECT_EQ(parse_error(good.substr(0, 7)), "t.npy: byte 7: truncated header");
  EXPECT_EQ(parse_error(good.substr(0, 9)), "t.npy: byte 9: truncated header");
  std::string version = good;
  version[6] = 4;
  EXPECT_EQ(parse_error(version),
            "t.npy: byte 6: unsupported .npy version 4.0 (expected 1.0, 2.0 or 3.0)");
  version[6] = 1;
  version[7] = 1;
  EXPECT_THAT(parse_error(version), HasSubstr("byte 6: unsupported .npy version 1.1"));
  EXPECT_EQ(parse_error(good.substr(0, 30)), "t.npy: byte 8: header length " +
                                                 std::to_string(kDict.size()) +
                                                 " runs past the end of the 30-byte file");
  // Version 2.0 reads 4 length bytes: 39 00 then the dict's first two, '{' 7B and '\'' 27, make
  // 0x277B0039.
  std::string v2 = good;
  v2[6] = 2;
  EXPECT_THAT(parse_error(v2), HasSubstr("byte 8: header length 662372409 runs past the end"));
}

TEST(Npy, RejectsUnsupportedDtypesAndLayouts) {
  const std::string data = double_bytes(1) + double_bytes(2);
  // Each: the text replaced, its replacement, where the error points, and the message.
  for (const auto& [from, to, where, message] : {
           std::tuple{"'<f8'", "'<f4'", "'<f4'",
                      "dtype '<f4' is not supported; expected float64 "
                      "('<f8' or '>f8')"},
           {"'<f8'", "'=f8'", "'=f8'",
            "dtype '=f8' does not say its byte order; expected '<f8' "
            "or '>f8'"},
           {"False", "Maybe", "Maybe", "fortran_order must be True or False"},
           {"(2,)", "()", "()", "0-dimensional arrays (shape ()) are not supported"},
           {"(2,)", "(1, 1, 2)", "2)", "arrays of more than two dimensions are not supported"},
           {"(2,)", "(2)", ")", "shape must be a tuple: a one-element tuple needs a comma"},
           {"(2,)", "[2]", "[2]", "shape must be a tuple"},
           {"(2,)", "(-2,)", "-2", "expected a non-negative integer in shape"},
           {"(2,)", "(2, 3 4)", "4)", "expected ',' or ')' in shape"},
           {"(2,)", "(99999999999999999999,)", "9", "array dimension is too large"},
       }) {
    const std::string dict = with(from, to);
    EXPECT_EQ(parse_error(npy(dict, data)), at(dict, where) + message) << dict;
  }
}

TEST(Npy, RejectsMalformedDicts) {
  const std::string data = double_bytes(1) + double_bytes(2);
  const std::string no_brace = "'descr': '<f8'";
  EXPECT_EQ(parse_error(npy(no_brace, data)),
            "t.npy: byte 10: the header must be a Python dict literal");
  const std::string extra = with("'shape'", "'extra': 1, 'shape'");
  EXPECT_EQ(parse_error(npy(extra, data)),
            at(extra, "'extra'") + "unexpected key 'extra' (expected descr, fortran_order, shape)");
  const std::string twice = with("'shape'", "'descr': '<f8', 'shape'");
  EXPECT_EQ(parse_error(npy(twice, data)),
            "t.npy: byte " + std::to_string(10 + twice.rfind("'descr'")) + ": key 'descr' repeats");
  const std::string missing = "{'descr': '<f8', 'shape': (2,)}";
  EXPECT_EQ(parse_error(npy(missing, data)), "t.npy: byte " + std::to_string(10 + missing.size()) +
                                                 ": the header has no 'fortran_order' key");
  const std::string after = kDict + " x";
  EXPECT_EQ(parse_error(npy(after, data)),
            at(after, "x") + "unexpected text after the header dict");
  const std::string colon = with("'descr':", "'descr'");
  EXPECT_EQ(parse_error(npy(colon, data)), at(colon, "'<f8'") + "expected ':' after a key");
  const std::string comma = with("False,", "False");
  EXPECT_EQ(parse_error(npy(comma, data)), at(comma, "'shape'") + "expected ',' or '}'");
  const std::string key = with("'descr'", "descr");
  EXPECT_EQ(parse_error(npy(key, data)), at(key, "descr") + "expected a quoted string");
  const std::string open = "{'descr': '<f8";
  EXPECT_EQ(parse_error(npy(open, data)), at(open, "'<f8") + "unterminated string");
  const std::string escape = with("'<f8'", "'<f\\x38'");
  EXPECT_EQ(parse_error(npy(escape, data)), at(escape, "\\") + "unsupported character in a string");
  EXPECT_EQ(parse_error(npy("", data)), "t.npy: byte 10: the header must be a Python dict literal");
}

TEST(Npy, DataSizeMustMatchTheShapeExactly) {
  const std::string data = double_bytes(1) + double_bytes(2);
  const std::size_t data_start = 10 + kDict.size();
  const std::string prefix = "t.npy: byte " + std::to_string(data_start) + ": shape ";
  EXPECT_EQ(parse_error(npy(kDict, data + "x")),
            prefix + "(2,) needs 2 x 1 float64 values, but the data holds 17 bytes");
  EXPECT_EQ(parse_error(npy(kDict, data.substr(0, 8))),
            prefix + "(2,) needs 2 x 1 float64 values, but the data holds 8 bytes");
  EXPECT_EQ(parse_error(npy(kDict, data + data)),
            prefix + "(2,) needs 2 x 1 float64 values, but the data holds 32 bytes");
  // Shapes whose size overflows 64 bits are refused before anything is allocated.
  const std::string huge = with("(2,)", "(1000000000000000000, 1000000000000000000)");
  EXPECT_THAT(parse_error(npy(huge, data)),
              HasSubstr("needs 1000000000000000000 x 1000000000000000000 float64 values, but the "
                        "data holds 16 bytes"));
  const std::string wraps = with("(2,)", "(4611686018427387904, 4)");  // 2^62 * 4 = 2^64 = 0
  EXPECT_THAT(parse_error(npy(wraps, "")), HasSubstr("but the data holds 0 bytes"));
  // Zero-sized arrays are fine, even with a huge other dimension.
  const Eigen::MatrixXd empty =
      parse_npy(npy(with("(2,)", "(1000000000000000000, 0)"), ""), "t.npy");
  EXPECT_EQ(empty.rows(), 1000000000000000000);
  EXPECT_EQ(empty.cols(), 0);
}

}  // namespace
}  // namespace lasyn
