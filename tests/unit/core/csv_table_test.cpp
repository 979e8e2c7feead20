#include "core/csv_table.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/csv_field.hpp"
#include "tests/support/error_text.hpp"

namespace lasyn {
namespace {
using testing::HasSubstr;
using testing_support::error_of;

TEST(CsvTable, ReadsWhatCsvLineWrites) {
  const std::vector<std::string> awkward = {"plain", "a,b", "say \"hi\"", "two\nlines", ""};
  const std::string text =
      csv_line({"a", "b", "c", "d", "e"}) + csv_line(awkward) + csv_line({"1", "2", "3", "4", "5"});
  const CsvTable table(text, "t.csv");
  ASSERT_EQ(table.rows(), 2u);
  for (std::size_t c = 0; c < awkward.size(); ++c) EXPECT_EQ(table.at(0, c), awkward[c]);
  EXPECT_EQ(table.text(1, "e"), "5");
  EXPECT_EQ(table.number(1, "d"), 4);
  // The quoted line break counts: the third record starts on line 4.
  EXPECT_THAT(table.error(1, "x").what(), HasSubstr("t.csv:4:"));
}

TEST(CsvTable, TakesCrlfAndSkipsBlankLines) {
  const CsvTable table("x,y\r\n1,\"2\"\r\n\r\n3,4\r\n", "t.csv");
  ASSERT_EQ(table.rows(), 2u);
  EXPECT_EQ(table.at(0, 1), "2");
  EXPECT_EQ(table.at(1, 0), "3");
  EXPECT_EQ(table.find("z"), std::nullopt);
  EXPECT_EQ(*table.find("y"), 1u);
}

TEST(CsvTable, NumbersReadNanWhenEmptyAndRefuseText) {
  const CsvTable table("v\n\nnan\n2.5x\n", "t.csv");
  // The blank line is skipped, as pandas does; "nan" reads as NaN.
  ASSERT_EQ(table.rows(), 2u);
  EXPECT_TRUE(std::isnan(table.number(0, "v")));
  EXPECT_EQ(error_of([&] { table.number(1, "v"); }), "t.csv:4: v: '2.5x' is not a number");
}

TEST(CsvTable, NamesTheLineOfEveryMalformedInput) {
  EXPECT_EQ(error_of([] { CsvTable("", "t.csv"); }), "t.csv: empty file: no header line");
  EXPECT_EQ(error_of([] { CsvTable("a,a\n", "t.csv"); }), "t.csv:1: column 'a' twice");
  EXPECT_EQ(error_of([] { CsvTable("a,\n", "t.csv"); }),
            "t.csv:1: an empty column name in the header");
  EXPECT_EQ(error_of([] { CsvTable("a,b\n1,2\n3\n", "t.csv"); }),
            "t.csv:3: 1 fields where the header has 2");
  EXPECT_EQ(error_of([] { CsvTable("a\n\"open\n\n", "t.csv"); }),
            "t.csv:2: a quoted field is not closed");
  EXPECT_EQ(error_of([] { CsvTable("a\n\"x\"y\n", "t.csv"); }),
            "t.csv:2: text after a quoted field's closing quote");
  EXPECT_EQ(error_of([] { CsvTable("a\n1\n", "t.csv").require("b"); }), "t.csv: no column 'b'");
}

}  // namespace
}  // namespace lasyn
