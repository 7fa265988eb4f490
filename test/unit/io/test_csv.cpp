// The strict CSV dialect and the observations reader: every row accounted for.
#include <gtest/gtest.h>

#include <unistd.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <cstring>
#include <random>
#include <sstream>

#include "sea_target_geolocation/csv.h"
#include "sea_target_geolocation/numbers.h"
#include "sea_target_geolocation/observations.h"
#include "sea_target_geolocation/results_writer.h"
#include "sea_target_geolocation/stream_csv.h"
#include "sea_target_geolocation/streams.h"
#include "sea_target_geolocation/truth.h"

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
  // A quoted field is an error of its row, not of the file.
  CsvReader q = CsvReader::fromText("a\n\"x\"\n1\n", "q.csv");
  CsvRow row;
  ASSERT_TRUE(q.next(row));
  EXPECT_EQ(row.line, 2u);
  EXPECT_STREQ(row.error, "quoted fields are not supported");
  EXPECT_TRUE(row.fields.empty());
  ASSERT_TRUE(q.next(row));
  EXPECT_EQ(row.error, nullptr);
  EXPECT_EQ(row.fields[0], "1");
  EXPECT_THROW(CsvReader::open("/nonexistent/x.csv"), CsvError);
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

// Issue 12: text that is not quite our CSV, as spreadsheets and power cuts make it.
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

TEST(Truth, SeveralRowsForATargetNeedStamps) {
  const auto path = std::filesystem::temp_directory_path() / ("seageo_truth_" + std::to_string(::getpid()) + ".csv");
  std::ofstream(path) << "target_id,lat_deg,lon_deg,height_m\n1,38.8,121.6,0\n2,38.9,121.6,0\n1,38.81,121.6,0\n";
  try {
    readTruthCsv(path.string());
    ADD_FAILURE() << "ambiguous truth accepted";
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find(":4: a second row for target 1 (first at line 2)"), std::string::npos) << e.what();
  }
  // With a byte-order mark before `stamp`, a moving target is still a track.
  std::ofstream(path) << "\xEF\xBB\xBFstamp,target_id,lat_deg,lon_deg,height_m\n10,1,38.8,121.6,0\n20,1,38.9,121.6,0\n";
  const TruthTable truth = readTruthCsv(path.string());
  EXPECT_FALSE(truth.isStatic(1));
  EXPECT_NEAR(truth.at(1, 15.0)->lat_deg, 38.85, 1e-12);
  std::filesystem::remove(path);
}

// A truth track's place for a stamp is guessed from the stamp (tracks are sampled
// steadily) and searched for when the guess misses: on steady, jittered, bunched and
// repeated stamps, at the ends, between and outside, it must be the interpolation
// between the last entry at or before the stamp and the next — done here by a scan.
TEST(Truth, InterpolatesBetweenTheEntriesAroundAnyStamp) {
  std::mt19937_64 rng(44);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int kind = 0; kind < 4; ++kind) {
    TruthTable truth;
    std::vector<std::pair<double, double>> entries;  // stamp, latitude
    double t = 100.0;
    for (int i = 0; i < 200; ++i) {
      if (kind == 1) t += 0.5 + unit(rng);                  // jittered
      else if (kind == 2) t += i < 150 ? 0.01 : 20.0;        // bunched, then sparse
      else if (kind == 3) t += i % 3 == 0 ? 0.0 : 1.0;       // repeated stamps
      else t += 1.0;                                         // steady
      entries.push_back({t, 38.0 + 0.001 * i});
      truth.add(7, t, {38.0 + 0.001 * i, 121.6, 0.0});
    }
    truth.finish();
    const double first = entries.front().first, last = entries.back().first;
    for (int k = 0; k < 2000; ++k) {
      const double stamp = k < 5 ? std::vector<double>{first, last, first - 1e-9, last + 1e-9, entries[77].first}[k]
                                 : first - 2.0 + (last - first + 4.0) * unit(rng);
      const auto got = truth.at(7, stamp);
      if (stamp < first || stamp > last) {
        EXPECT_FALSE(got) << stamp;
        continue;
      }
      ASSERT_TRUE(got) << stamp;
      std::size_t upper = 0;
      while (upper < entries.size() && !(stamp < entries[upper].first)) ++upper;
      double expected = entries.back().second;
      if (upper < entries.size()) {
        const auto &a = entries[upper - 1], &b = entries[upper];
        expected = a.second + (b.first > a.first ? (stamp - a.first) / (b.first - a.first) : 0.0) * (b.second - a.second);
      }
      ASSERT_NEAR(got->lat_deg, expected, 1e-12) << "kind " << kind << " stamp " << stamp;
      ASSERT_NEAR(truth.ecefAt(7, stamp)->lat_deg, expected, 1e-12);
    }
    EXPECT_FALSE(truth.at(7, NAN));
    EXPECT_FALSE(truth.at(8, first));
  }
}

TEST(Numbers, StrictDecimalParsing) {
  EXPECT_DOUBLE_EQ(*parseNumber("1.5"), 1.5);
  EXPECT_DOUBLE_EQ(*parseNumber("-0.25"), -0.25);
  EXPECT_DOUBLE_EQ(*parseNumber("+3"), 3.0);
  EXPECT_DOUBLE_EQ(*parseNumber("1e3"), 1000.0);
  EXPECT_FALSE(parseNumber(""));
  EXPECT_FALSE(parseNumber("1,5"));
  EXPECT_FALSE(parseNumber("1.5m"));
  EXPECT_FALSE(parseNumber("abc"));
  EXPECT_FALSE(parseNumber("++1"));
  EXPECT_FALSE(parseNumber("0x10"));
  // nan and inf parse, so that validation can say what is wrong with them.
  EXPECT_TRUE(std::isnan(*parseNumber("nan")));
  EXPECT_TRUE(std::isinf(*parseNumber("-inf")));
}

// parseNumber's fast path for plain decimals must equal from_chars bit for bit:
// random digit strings of every length (up to 17 digits, past the 2^53 limit),
// signs, leading and trailing zeros, every position of the point.
TEST(Numbers, FastPathEqualsFromCharsBitForBit) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> length(1, 18), digit(0, 9), coin(0, 3);
  int checked = 0;
  for (int i = 0; i < 300000; ++i) {
    std::string text = coin(rng) == 0 ? "-" : "";
    const int n = length(rng);
    const int point = std::uniform_int_distribution<int>(-1, n)(rng);  // -1: no point
    for (int k = 0; k < n; ++k) {
      if (k == point) text += '.';
      text += static_cast<char>('0' + (coin(rng) == 0 ? 0 : digit(rng)));
    }
    if (point == n) text += '.';
    double reference = 0.0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), reference);
    const bool valid = r.ec == std::errc() && r.ptr == text.data() + text.size();
    const auto parsed = parseNumber(text);
    ASSERT_EQ(parsed.has_value(), valid) << "'" << text << "'";
    if (!valid) continue;
    ++checked;
    ASSERT_EQ(std::memcmp(&*parsed, &reference, sizeof reference), 0) << "'" << text << "': " << *parsed << " vs " << reference;
  }
  EXPECT_GT(checked, 250000);
  EXPECT_EQ(*parseNumber("1682899200.000521"), 1682899200.000521);
  EXPECT_TRUE(std::signbit(*parseNumber("-0.0")));
  EXPECT_FALSE(parseNumber("-"));
  EXPECT_FALSE(parseNumber("."));
  EXPECT_FALSE(parseNumber("1.2.3"));
}

TEST(Stamps, BothFormsUtc) {
  // 2023-05-01T12:00:00Z is 1682942400 s after the epoch.
  EXPECT_DOUBLE_EQ(*parseStamp("1682942400.25"), 1682942400.25);
  EXPECT_NEAR(*parseStamp("2023-05-01 12:00:00.250"), 1682942400.25, 1e-6);
  EXPECT_NEAR(*parseStamp("2023-05-01T12:00:00.250"), 1682942400.25, 1e-6);
  EXPECT_NEAR(*parseStamp("2023-05-01T12:00:00Z"), 1682942400.0, 1e-6);
  EXPECT_NEAR(*parseStamp("2024-02-29 00:00:00"), 1709164800.0, 1e-6);  // leap day
  EXPECT_NEAR(*parseStamp("1970-01-01 00:00:00.000001"), 1e-6, 1e-9);
}

TEST(Stamps, MalformedOrImpossibleAreRejected) {
  for (const char* bad : {"", "yesterday", "2023-02-30 00:00:00", "2023-13-01 00:00:00", "2023-05-01 24:00:00",
                          "2023-05-01 12:00", "2023/05/01 12:00:00", "2023-05-01 12:00:00.", "2023-05-01 12:00:00.5x",
                          "2023-05-01_12:00:00", "nan", "inf"}) {
    EXPECT_FALSE(parseStamp(bad).has_value()) << bad;
  }
}

TEST(Format, FixedDecimalsWithoutNegativeZero) {
  std::string s;
  appendFixed(s, 38.925867637, 9);
  s += ' ';
  appendFixed(s, -0.00001, 4);
  s += ' ';
  appendFixed(s, 1.25, 1);
  EXPECT_EQ(s, "38.925867637 0.0000 1.2");
  // Ties and carries: 0.125 is exact in binary, so it is a true tie (to even).
  s.clear();
  for (double v : {0.125, 0.375, 9.9999996, -0.0000004, 1682906399.9994555}) {
    appendFixed(s, v, v == 1682906399.9994555 ? 6 : (v > 1 ? 6 : 2));
    s += ' ';
  }
  EXPECT_EQ(s, "0.12 0.38 10.000000 0.00 1682906399.999455 ");  // as printf %.Nf gives
}

TEST(Format, FastPathAgreesWithCorrectlyRoundedToChars) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> magnitude(-9, 9), mantissa(-1, 1);
  int mismatches = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double v = mantissa(rng) * std::pow(10.0, magnitude(rng));
    const int decimals = i % 11;
    std::string fast;
    appendFixed(fast, v, decimals);
    char buffer[128];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::fixed, decimals).ptr;
    std::string exact(buffer, end);
    if (exact.find_first_not_of("-0.") == std::string::npos && exact[0] == '-') exact.erase(0, 1);
    if (fast != exact) {
      ++mismatches;
      ADD_FAILURE() << v << " with " << decimals << " decimals: " << fast << " vs " << exact;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

const char* kHeader =
    "id,ins_lat_deg,ins_lon_deg,ins_height_m,heading_deg,pitch_deg,roll_deg,pan_deg,tilt_deg,focal_mm,u_px,v_px";

TEST(Observations, EveryRowComesBackWithItsLineAndAnyErrorNamed) {
  std::string text = std::string(kHeader) + ",surface_height_m\n";
  text += "ok,38.8,121.6,86.9,246.5,-0.2,2.1,36.9,1.8,50,240,336,\n";   // empty surface = model
  text += "surveyed,38.8,121.6,86.9,246.5,-0.2,2.1,36.9,1.8,50,240,336,12.5\n";
  text += "bad,38.8,121.6,86.9,north,-0.2,2.1,36.9,1.8,50,240,336,\n";
  text += "short,38.8,121.6\n";
  text += "nan,38.8,121.6,nan,246.5,-0.2,2.1,36.9,1.8,50,240,336,\n";
  CsvReader reader = CsvReader::fromText(text, "obs.csv");
  const auto records = readObservations(reader, false);
  ASSERT_EQ(records.size(), 5u);
  EXPECT_TRUE(records[0].parsed());
  EXPECT_FALSE(records[0].observation.surface_height_m.has_value());
  EXPECT_DOUBLE_EQ(*records[1].observation.surface_height_m, 12.5);
  EXPECT_FALSE(records[2].parsed());
  EXPECT_NE(records[2].parse_error.find("heading_deg"), std::string::npos);
  EXPECT_EQ(records[2].line, 4u);
  EXPECT_FALSE(records[3].parsed());
  EXPECT_EQ(records[3].id, "short");
  // NaN parses; the locator turns it into INVALID_INPUT.
  EXPECT_TRUE(records[4].parsed());
}

// A three-axis gimbal: roll_deg in pod.csv and pod_roll_deg in observations (their
// roll_deg is the INS's), optional, written only when a roll is not zero.
TEST(Observations, GimbalRollIsAnOptionalColumn) {
  std::string text = std::string(kHeader) + ",pod_roll_deg\n";
  text += "a,38.8,121.6,86.9,246.5,-0.2,2.1,36.9,1.8,50,240,336,-12.5\n";
  CsvReader reader = CsvReader::fromText(text, "obs.csv");
  const auto records = readObservations(reader, false);
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].observation.pod.roll_deg, -12.5);
  EXPECT_EQ(records[0].observation.ins.roll_deg, 2.1);

  const std::string dir = ::testing::TempDir();
  std::vector<PodSample> pod{{10.0, {30.0, -5.0, 50.0}}, {10.02, {30.5, -5.5, 50.0}}};
  writePodCsv(dir + "/two_axis.csv", pod);
  std::ifstream two_axis(dir + "/two_axis.csv");
  std::string header;
  std::getline(two_axis, header);
  EXPECT_EQ(header, "stamp,pan_deg,tilt_deg,focal_mm");
  pod[1].pod.roll_deg = 179.25;
  writePodCsv(dir + "/three_axis.csv", pod);
  RecordedStreams streams;
  readPodCsv(dir + "/three_axis.csv", streams);
  ASSERT_EQ(streams.pod.size(), 2u);
  EXPECT_EQ(streams.pod[0].pod.roll_deg, 0.0);
  EXPECT_EQ(streams.pod[1].pod.roll_deg, 179.25);
}

TEST(Observations, TruthColumnsRequiredForCalibration) {
  CsvReader reader = CsvReader::fromText(std::string(kHeader) + "\n", "obs.csv");
  EXPECT_THROW(readObservations(reader, true), CsvError);
  CsvReader partial = CsvReader::fromText(std::string(kHeader) + ",truth_lat_deg\n", "obs.csv");
  EXPECT_THROW(readObservations(partial, false), CsvError);
}

TEST(ResultWriter, NoNaNEverAndEmptyFieldsForFailedRows) {
  std::ostringstream out;
  {
    ResultWriter writer(out, OutputFormat::Csv, {"id"}, true);
    Geolocation failed;
    failed.status = Status::InvalidInput;
    failed.lat_deg = std::nan("");
    writer.write({"x"}, {std::nan(""), 3.0}, failed, std::nullopt);
    Geolocation ok;
    ok.status = Status::Ok;
    ok.lat_deg = 38.5;
    writer.write({"y"}, {1.0, 2.0}, ok, TruthError{1.5, 0.001});
  }
  const std::string s = out.str();
  EXPECT_EQ(s.find("nan"), std::string::npos) << s;
  EXPECT_NE(s.find("x,,3.000,INVALID_INPUT,,,,,,,,,,\n"), std::string::npos) << s;
  EXPECT_NE(s.find("y,1.000,2.000,OK,38.500000000,"), std::string::npos) << s;
  EXPECT_NE(s.find(",1.5000,0.00100000\n"), std::string::npos) << s;
}

TEST(ResultWriter, JsonEscapesAndCarriesTheReason) {
  std::ostringstream out;
  {
    ResultWriter writer(out, OutputFormat::Json, {"id"}, false);
    Geolocation failed;
    failed.status = Status::NoIntersection;
    failed.detail = "line of sight does not descend";
    writer.write({"a\"b"}, {1.0, 2.0}, failed, std::nullopt);
  }
  EXPECT_EQ(out.str(),
            "{\"id\":\"a\\\"b\",\"status\":\"NO_INTERSECTION\",\"detail\":\"line of sight does not descend\","
            "\"u_px\":1.000,\"v_px\":2.000}\n");
}

}  // namespace
}  // namespace sea_target_geolocation
