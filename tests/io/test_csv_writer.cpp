// CSV fields and rows as RFC 4180 has them, against hand-written text.
#include <gtest/gtest.h>

#include <string>

#include "io/csv_writer.h"

using namespace markerlab;

TEST(CsvWriter, PlainFieldsStayAsTheyAre) {
  EXPECT_EQ(csvField("Ada"), "Ada");
  EXPECT_EQ(csvField("BrowInner_L"), "BrowInner_L");
  EXPECT_EQ(csvField(""), "");
  EXPECT_EQ(csvField("a b;c"), "a b;c");  // only comma, quote and line breaks need quotes
}

TEST(CsvWriter, FieldsWithCommasQuotesOrLineBreaksAreQuoted) {
  EXPECT_EQ(csvField("Ada, take 2"), "\"Ada, take 2\"");
  EXPECT_EQ(csvField("the \"best\" set"), "\"the \"\"best\"\" set\"");
  EXPECT_EQ(csvField("\""), "\"\"\"\"");
  EXPECT_EQ(csvField("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csvField("carriage\rreturn"), "\"carriage\rreturn\"");
  EXPECT_EQ(csvField(","), "\",\"");
}

TEST(CsvWriter, NumbersHaveAtMostSixSignificantDigits) {
  EXPECT_EQ(csvNumber(0.4), "0.4");  // not 0.40000000000000002
  EXPECT_EQ(csvNumber(1.0 / 3.0), "0.333333");
  EXPECT_EQ(csvNumber(2.0 / 3.0), "0.666667");
  EXPECT_EQ(csvNumber(0.1 + 0.2), "0.3");
  EXPECT_EQ(csvNumber(1.0), "1");
  EXPECT_EQ(csvNumber(0.0), "0");
  EXPECT_EQ(csvNumber(123456.0), "123456");
  EXPECT_EQ(csvNumber(1234567.0), "1.23457e+06");
  EXPECT_EQ(csvNumber(-0.000012345678), "-1.23457e-05");
}

TEST(CsvWriter, ARowJoinsItsFieldsQuotedAsNeeded) {
  EXPECT_EQ(csvRow({"actor", "k", "marker"}), "actor,k,marker\n");
  EXPECT_EQ(csvRow({"Ada, take 2", "3", "say \"hi\"", csvNumber(0.25)}),
            "\"Ada, take 2\",3,\"say \"\"hi\"\"\",0.25\n");
  EXPECT_EQ(csvRow({"", ""}), ",\n");  // empty fields keep their place
  EXPECT_EQ(csvRow({}), "\n");
}
