#include "core/csv.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"

namespace gaitlab {
namespace {

using ::testing::HasSubstr;

std::string error_of(const std::string& text, const CsvOptions& options = {}) {
  try {
    parse_csv(text, "f.csv", options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Csv, ReadsCommentsHeaderAndRows) {
  const CsvTable t = parse_csv("# objectives: f1:min\nf1,f2\n1,2\n3,4\n", "f.csv");
  EXPECT_EQ(t.comment_value("objectives"), "f1:min");
  EXPECT_EQ(t.columns, (std::vector<std::string>{"f1", "f2"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_FALSE(t.headerless);
  EXPECT_EQ(t.number(1, t.column("f2")), 4.0);
}

// A header naming a column twice is refused, naming the file, the column and both positions.
TEST(Csv, RefusesARepeatedColumnName) {
  const std::string e = error_of("individual,speed,lateral,speed\n0,1,2,3\n");
  EXPECT_THAT(e, HasSubstr("'f.csv'"));
  EXPECT_THAT(e, HasSubstr("column 'speed' appears twice"));
  EXPECT_THAT(e, HasSubstr("columns 2 and 4"));
}

// A first row of numbers is data, never a header: without column names it is an error ...
TEST(Csv, NumericFirstRowIsNotAHeader) {
  const std::string e = error_of("0.1,0.2\n0.3,0.4\n0.5,0.6\n");
  EXPECT_THAT(e, HasSubstr("'f.csv' line 1"));
  EXPECT_THAT(e, HasSubstr("not a header"));
  EXPECT_THAT(error_of("# comment\nnan,1\n"), HasSubstr("line 2"));  // nan is a number too
}

// ... and with them every row, the first included, is data.
TEST(Csv, HeaderlessRowsAllKeptWhenTheReaderNamesColumns) {
  CsvOptions o;
  o.headerless_columns = {"x0", "x1"};
  const CsvTable t = parse_csv("0.1,0.2\n0.3,0.4\n0.5,0.6\n", "f.csv", o);
  EXPECT_TRUE(t.headerless);
  ASSERT_EQ(t.rows.size(), 3u);
  EXPECT_EQ(t.number(0, t.column("x0")), 0.1);
  // A named header is still a header when the reader allows headerless files.
  const CsvTable named = parse_csv("x1,x0\n0.1,0.2\n", "f.csv", o);
  EXPECT_FALSE(named.headerless);
  EXPECT_EQ(named.rows.size(), 1u);
  EXPECT_EQ(named.number(0, named.column("x0")), 0.2);
  // The width must match the columns the reader names.
  const std::string e = error_of("0.1,0.2,0.3\n", o);
  EXPECT_THAT(e, HasSubstr("3 fields, expected 2"));
}

// A log appended as a run goes keeps the rows before a torn tail; a last line without its
// newline is torn even when its field count is right (0.12 may be the start of 0.1234).
TEST(Csv, KeepRowsBeforeDamage) {
  CsvOptions o;
  o.keep_rows_before_damage = true;
  const CsvTable cut = parse_csv("g,f\n1,0.5\n2,0.12", "log.csv", o);
  EXPECT_TRUE(cut.damaged);
  ASSERT_EQ(cut.rows.size(), 1u);
  const CsvTable ragged = parse_csv("g,f\n1,0.5\n2\n3,0.25\n", "log.csv", o);
  EXPECT_TRUE(ragged.damaged);
  EXPECT_EQ(ragged.rows.size(), 1u);
  const CsvTable whole = parse_csv("g,f\n1,0.5\n2,0.25\n", "log.csv", o);
  EXPECT_FALSE(whole.damaged);
  EXPECT_EQ(whole.rows.size(), 2u);
  EXPECT_TRUE(parse_csv("g,", "log.csv", o).columns.empty());  // torn inside the header
  // Without the option a ragged row is an error naming the file and line.
  EXPECT_THAT(error_of("g,f\n1,0.5\n2\n"), HasSubstr("'f.csv' line 3"));
}

TEST(Csv, NumericRow) {
  EXPECT_TRUE(numeric_row({"1", "-2.5e3", "inf", "nan"}));
  EXPECT_FALSE(numeric_row({"1", "x0"}));
  EXPECT_FALSE(numeric_row({"1", ""}));
  EXPECT_FALSE(numeric_row({}));
}

}  // namespace
}  // namespace gaitlab

namespace gaitlab {
namespace {

// A bad value names the file, not only its row and column (issue 34).
TEST(CsvNumbers, ABadValueNamesTheFileRowAndColumn) {
  const CsvTable t = parse_csv("a,b\n1,x\n2,inf\n", "runs/front.csv");
  try {
    (void)t.number(0, 1);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "'runs/front.csv' row 1, column 'b': 'x' is not a number");
  }
  try {
    (void)t.number(1, 1);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "'runs/front.csv' row 2, column 'b': value is not finite (inf)");
  }
}

}  // namespace
}  // namespace gaitlab
