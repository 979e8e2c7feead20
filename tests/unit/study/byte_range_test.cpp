#include "study/byte_range.hpp"

#include <gtest/gtest.h>

namespace lasyn {
namespace {

using Kind = ByteRange::Kind;

void expect_range(const char* header, std::uint64_t size, Kind kind, std::uint64_t first = 0,
                  std::uint64_t last = 0) {
  const ByteRange r = resolve_byte_range(header, size);
  EXPECT_EQ(r.kind, kind) << header;
  if (kind == Kind::partial) {
    EXPECT_EQ(r.first, first) << header;
    EXPECT_EQ(r.last, last) << header;
  }
}

TEST(ByteRange, AnswersSingleRangesAsRfc9110Says) {
  expect_range("bytes=0-99", 1000, Kind::partial, 0, 99);
  expect_range("bytes=0-1", 1000, Kind::partial, 0, 1);  // Safari's first probe
  expect_range("bytes=500-", 1000, Kind::partial, 500, 999);
  expect_range("bytes=990-5000", 1000, Kind::partial, 990, 999);  // past the end: up to it
  expect_range("bytes=-10", 1000, Kind::partial, 990, 999);       // the last 10
  expect_range("bytes=-5000", 1000, Kind::partial, 0, 999);
  expect_range("bytes=999-999", 1000, Kind::partial, 999, 999);
}

TEST(ByteRange, RefusesRangesOutsideTheFile) {
  expect_range("bytes=1000-", 1000, Kind::unsatisfiable);
  expect_range("bytes=2000-3000", 1000, Kind::unsatisfiable);
  expect_range("bytes=-0", 1000, Kind::unsatisfiable);
  expect_range("bytes=0-", 0, Kind::unsatisfiable);
}

TEST(ByteRange, IgnoresWhatItDoesNotAnswer) {
  for (const char* header : {"", "bytes=", "bytes=-", "items=0-1", "bytes=5-2", "bytes=0-1,5-6",
                             "bytes=a-b", "bytes=0-1x", "bytes=99999999999999999999999-"})
    expect_range(header, 1000, Kind::whole);
}

}  // namespace
}  // namespace lasyn
