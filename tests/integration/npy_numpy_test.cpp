// .npy files checked against NumPy itself: what lasyn writes, numpy.load reads bit for bit, and
// what numpy.save writes (C and Fortran order, big-endian, 1-D, version 2.0), lasyn reads.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <sstream>
#include <vector>

#include "core/files.hpp"
#include "formats/npy.hpp"
#include "tests/support/command.hpp"
#include "tests/support/oracles.hpp"
#include "tests/support/scratch_dir.hpp"

namespace lasyn {
namespace {
using testing_support::CommandResult;
using testing_support::missing_python_modules;
using testing_support::oracle_missing;

using testing_support::run_command;
using testing_support::ScratchDir;

std::string python(const std::string& script, const std::string& arguments) {
  const CommandResult r = run_command("/usr/bin/python3 -c '" + script + "' " + arguments);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string hex_bits(double value) {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx",
                static_cast<unsigned long long>(std::bit_cast<std::uint64_t>(value)));
  return buffer;
}

// Each element's bits in C order, as NumPy's ravel() lists them.
std::vector<std::string> row_major_bits(const Eigen::MatrixXd& m) {
  std::vector<std::string> out;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(hex_bits(m(r, c)));
  }
  return out;
}

TEST(NpyNumpy, NumpyLoadsWhatLasynWritesBitForBit) {
  if (oracle_missing(missing_python_modules({"numpy"}))) return;
  ScratchDir dir("npy_numpy_load");
  Eigen::MatrixXd m(3, 5);
  m << -0.0, std::numeric_limits<double>::denorm_min(), 1e300, -1e-300, M_PI,  //
      1.0 / 3.0, std::numeric_limits<double>::max(), 2.5e-310, -7, 0.1,        //
      std::numeric_limits<double>::infinity(), std::nan(""), 1e15 + 0.5, -2, 6.02214076e23;
  write_npy(dir / "m.npy", m);
  write_npy(dir / "empty.npy", Eigen::MatrixXd(0, 3));
  const std::string out = python(
      "import sys, numpy\n"
      "a = numpy.load(sys.argv[1])\n"
      "print(a.dtype.str, a.shape, a.flags.c_contiguous)\n"
      "print(\" \".join(\"%016x\" % b for b in a.view(numpy.uint64).ravel()))\n"
      "print(\" \".join(\"%.17g\" % v for v in a.ravel()))\n"
      "print(numpy.load(sys.argv[2]).shape)\n",
      (dir / "m.npy").string() + " " + (dir / "empty.npy").string());
  std::istringstream lines(out);
  std::string header, bits, decimals, empty_shape;
  std::getline(lines, header);
  std::getline(lines, bits);
  std::getline(lines, decimals);
  std::getline(lines, empty_shape);
  EXPECT_EQ(header, "<f8 (3, 5) True");
  EXPECT_EQ(words(bits), row_major_bits(m));
  // The decimal text, read back, is the same double (NaN aside, which has no decimal).
  const std::vector<std::string> values = words(decimals);
  ASSERT_EQ(values.size(), 15u);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double expected = m(static_cast<Eigen::Index>(i / 5), static_cast<Eigen::Index>(i % 5));
    if (std::isnan(expected)) {
      EXPECT_EQ(values[i], "nan");
    } else {
      EXPECT_EQ(hex_bits(std::strtod(values[i].c_str(), nullptr)), hex_bits(expected)) << i;
    }
  }
  EXPECT_EQ(empty_shape, "(0, 3)");
}

TEST(NpyNumpy, LasynReadsWhatNumpySaves) {
  if (oracle_missing(missing_python_modules({"numpy"}))) return;
  ScratchDir dir("npy_numpy_save");
  const std::string out = python(
      "import sys, numpy\n"
      "d = sys.argv[1]\n"
      "a = (numpy.arange(12.0).reshape(3, 4) - 5) / 7\n"
      "a[0, 0] = -0.0; a[1, 2] = 5e-324; a[2, 3] = 1e300\n"
      "numpy.save(d + \"/c.npy\", a)\n"
      "numpy.save(d + \"/f.npy\", numpy.asfortranarray(a))\n"
      "numpy.save(d + \"/big.npy\", a.astype(\">f8\"))\n"
      "numpy.save(d + \"/v.npy\", a[:, 1].copy())\n"
      "with open(d + \"/v2.npy\", \"wb\") as f:\n"
      "  numpy.lib.format.write_array(f, a, version=(2, 0))\n"
      "print(\" \".join(\"%016x\" % b for b in a.view(numpy.uint64).ravel()))\n"
      "print(\" \".join(\"%016x\" % b for b in a[:, 1].copy().view(numpy.uint64)))\n",
      dir.path().string());
  std::istringstream lines(out);
  std::string matrix_bits, column_bits;
  std::getline(lines, matrix_bits);
  std::getline(lines, column_bits);
  ASSERT_EQ(words(matrix_bits).size(), 12u);

  // Make sure each file exercises the header variant it is meant to.
  EXPECT_THAT(read_file(dir / "f.npy"), testing::HasSubstr("'fortran_order': True"));
  EXPECT_THAT(read_file(dir / "big.npy"), testing::HasSubstr("'descr': '>f8'"));
  EXPECT_EQ(read_file(dir / "v2.npy").substr(6, 2), std::string("\x02\x00", 2));

  for (const char* name : {"c.npy", "f.npy", "big.npy", "v2.npy"}) {
    const Eigen::MatrixXd m = read_npy(dir / name);
    ASSERT_EQ(m.rows(), 3) << name;
    ASSERT_EQ(m.cols(), 4) << name;
    EXPECT_EQ(row_major_bits(m), words(matrix_bits)) << name;
  }
  const Eigen::MatrixXd column = read_npy(dir / "v.npy");
  ASSERT_EQ(column.cols(), 1);
  EXPECT_EQ(row_major_bits(column), words(column_bits));
}

}  // namespace
}  // namespace lasyn
