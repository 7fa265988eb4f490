// The strict CSV dialect: columns by name, errors that name the file and line, every
// row accounted for.
#include <gtest/gtest.h>

#include <string>

#include "sea_target_geolocation/io/csv.h"

namespace sea_target_geolocation {
namespace {

TEST(Csv, ColumnsByNameCommentsBlankLinesAndCrlf) {
  CsvReader r = CsvReader::fromText("# a comment\n\nb, a ,extra\r\n1,2,x\r\n  \n# another\n3,4,y", "t.csv");
  EXPECT_EQ(*r.column("a"), 1u);
  EXPECT_EQ(*r.column("b"), 0u);
  EXPECT_FALSE(r.column("c").has_value());
  CsvRow row;
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.line, 4u);
  EXPECT_EQ(row.fields[1], "2");
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.line, 7u);
  EXPECT_EQ(row.fields[2], "y");  // last line without newline still read
  EXPECT_FALSE(r.next(row));
}

TEST(Csv, ErrorsNameFileAndLine) {
  try {
    CsvReader::fromText("a,b\n1,2\n", "obs.csv").requireColumn("pan_deg");
    FAIL();
  } catch (const CsvError& e) {
    // The message names what the header does have.
    EXPECT_STREQ(e.what(), "obs.csv:1: missing column 'pan_deg' (the header has 2 columns: 'a', 'b')");
  }
  EXPECT_THROW(CsvReader::fromText("", "empty.csv"), CsvError);
  EXPECT_THROW(CsvReader::fromText("# only comments\n\n", "c.csv"), CsvError);
  EXPECT_THROW(CsvReader::fromText("a,,b\n", "h.csv"), CsvError);
  EXPECT_THROW(CsvReader::fromText("a,a\n", "d.csv"), CsvError);
  // A quote left open is an error of its row, not of the file.
  CsvReader q = CsvReader::fromText("a\n\"x\n1\n", "q.csv");
  CsvRow row;
  ASSERT_TRUE(q.next(row));
  EXPECT_EQ(row.line, 2u);
  EXPECT_NE(std::string(row.error).find("quoted field not closed"), std::string::npos) << row.error;
  EXPECT_TRUE(row.fields.empty());
  ASSERT_TRUE(q.next(row));
  EXPECT_EQ(row.error, nullptr);
  EXPECT_EQ(row.fields[0], "1");
  EXPECT_THROW(CsvReader::open("/nonexistent/x.csv"), CsvError);
}

TEST(Csv, QuotedFieldsAreReadAsRfc4180HasThem) {
  // As pandas and spreadsheets write them: every field quoted, commas and quotes inside.
  CsvReader r = CsvReader::fromText(
      "\"stamp\",\"u_px\",\"label\"\n\"1.5\", 320 ,\"boat, small\"\n2.5,\"\",\"say \"\"raft\"\"\"\n3.5,5\",\" x \"  \r\n",
      "q.csv");
  EXPECT_EQ(*r.column("stamp"), 0u);
  EXPECT_EQ(*r.column("label"), 2u);
  CsvRow a, b, c;
  ASSERT_TRUE(r.next(a));
  ASSERT_EQ(a.error, nullptr) << a.error;
  ASSERT_EQ(a.fields.size(), 3u);
  EXPECT_EQ(a.fields[0], "1.5");
  EXPECT_EQ(a.fields[1], "320");
  EXPECT_EQ(a.fields[2], "boat, small");  // (a view into the file, valid with the reader)
  ASSERT_TRUE(r.next(b));
  ASSERT_EQ(b.error, nullptr) << b.error;
  EXPECT_EQ(b.fields[1], "") << "a quoted empty field is empty";
  EXPECT_EQ(b.fields[2], "say \"raft\"") << "unescaped";
  ASSERT_TRUE(r.next(c));
  ASSERT_EQ(c.error, nullptr) << c.error;
  EXPECT_EQ(c.fields[1], "5\"") << "a quote inside an unquoted field is a character of it";
  EXPECT_EQ(c.fields[2], " x ") << "a quoted field keeps its blanks";
  EXPECT_FALSE(r.next(c));
}

TEST(Csv, ALineBreakInsideQuotesIsOneRowErrorForTheWholeRecord) {
  // RFC 4180 allows it; this dialect does not read it, but its lines are one record:
  // never rows of their own, misread by column.
  CsvReader r = CsvReader::fromText("a,b\n1,\"two\nlines, 7\nand three\",9\n4,5\n\"x\"y,6\n", "q.csv");
  CsvRow row;
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.line, 2u);
  ASSERT_NE(row.error, nullptr);
  EXPECT_NE(std::string(row.error).find("line breaks inside quotes"), std::string::npos) << row.error;
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.line, 5u);
  ASSERT_EQ(row.error, nullptr) << row.error;
  EXPECT_EQ(row.fields[0], "4");
  ASSERT_TRUE(r.next(row));
  EXPECT_EQ(row.line, 6u);
  ASSERT_NE(row.error, nullptr);
  EXPECT_NE(std::string(row.error).find("after the closing quote"), std::string::npos) << row.error;
  EXPECT_FALSE(r.next(row));
  // A quote that never closes is an error of its line alone: the rows after it are read.
  std::string text = "a,b\n\"open,1\n";
  for (int i = 0; i < 300; ++i) text += std::to_string(i) + ",1\n";
  CsvReader open = CsvReader::fromText(text, "open.csv");
  ASSERT_TRUE(open.next(row));
  EXPECT_NE(row.error, nullptr);
  int rows = 0;
  while (open.next(row)) rows += row.error == nullptr;
  EXPECT_EQ(rows, 300);
}

TEST(Csv, TruncatedLastLineIsAnIncompleteRow) {
  CsvReader r = CsvReader::fromText("a,b,c\n1,2,3\n4,5", "t.csv");
  CsvRow row;
  ASSERT_TRUE(r.next(row));
  EXPECT_TRUE(r.complete(row));
  ASSERT_TRUE(r.next(row));
  EXPECT_FALSE(r.complete(row));
  EXPECT_EQ(r.where(row), "t.csv:3");
}

// Text that is not quite our CSV, as spreadsheets and power cuts make it.
TEST(Csv, ByteOrderMarkIsSkippedAndUtf16IsRefusedByName) {
  CsvReader bom = CsvReader::fromText("\xEF\xBB\xBFstamp,target_id\n1,2\n", "truth.csv");
  EXPECT_EQ(bom.header()[0], "stamp");
  EXPECT_TRUE(bom.column("stamp").has_value());
  try {
    CsvReader::fromText(std::string("\xFF\xFEs\0t\0", 6), "w.csv");
    FAIL();
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find("UTF-16"), std::string::npos) << e.what();
  }
}

TEST(Csv, BinaryAndOverlongLinesAreRowErrors) {
  std::string text = "a,b\n1,2\n";
  text += std::string("3,\0\0\x01", 6) + "\n";   // NUL bytes: a power-loss tail
  text += std::string(5000, '7') + ",1\n";          // longer than any row of ours
  text += "4,5\r\n";                                 // a CRLF ending is fine
  text += "6,\r7\n";                                 // a carriage return inside is not
  CsvReader r = CsvReader::fromText(text, "d.csv");
  CsvRow row;
  const char* expected[] = {nullptr, "control or NUL bytes in the line (binary data)", "line longer than 4096 bytes",
                            nullptr, "control or NUL bytes in the line (binary data)"};
  for (const char* error : expected) {
    ASSERT_TRUE(r.next(row));
    if (error) {
      EXPECT_STREQ(row.error, error) << "line " << row.line;
      EXPECT_TRUE(row.fields.empty());
    } else {
      EXPECT_EQ(row.error, nullptr) << "line " << row.line;
      EXPECT_EQ(row.fields.size(), 2u);
    }
  }
  EXPECT_FALSE(r.next(row));
  EXPECT_THROW(CsvReader::fromText(std::string("a,\0b\n", 5), "h.csv"), CsvError);  // in the header: the file
}

TEST(Csv, AMissingColumnNamesWhatTheHeaderHasAndWhatItLooksLike) {
  auto message = [](const std::string& header) {
    try {
      CsvReader::fromText(header + "\n", "ins.csv").requireColumn("lat_deg");
    } catch (const CsvError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("stamp;lat_deg;lon_deg").find("the header has 1 column: 'stamp;lat_deg;lon_deg'; it looks separated by ';'"),
            std::string::npos);
  EXPECT_NE(message("stamp\tlat_deg").find("separated by tabs"), std::string::npos);
  EXPECT_NE(message("STAMP,LAT_DEG").find("'STAMP', 'LAT_DEG'; column names are lower case"), std::string::npos);
}

}  // namespace
}  // namespace sea_target_geolocation
