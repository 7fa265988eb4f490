// Numbers as the files carry them: strict decimal parsing, fixed decimals, UTC stamps,
// ISO times and degrees-decimal-minutes.
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <random>
#include <string>

#include "sea_target_geolocation/core/numbers.h"

namespace sea_target_geolocation {
namespace {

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

// isoTime writes its digits itself: the same text as strftime and printf would, for
// stamps from 1970 to 2200 and every number of decimals.
TEST(Numbers, IsoTimeEqualsStrftime) {
  std::mt19937_64 random(29);
  std::uniform_real_distribution<double> stamps(0.0, 7.3e9);
  int mismatches = 0;
  for (int k = 0; k < 20000; ++k) {
    const double stamp = k < 10 ? 86400.0 * k - 0.0004 * k : stamps(random);
    const int decimals = k % 7;
    const double scale = std::pow(10.0, decimals), units = std::round(stamp * scale);
    const double whole = std::floor(units / scale);
    const std::time_t t = static_cast<std::time_t>(whole);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char text[64];
    std::size_t n = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
    if (decimals > 0) {
      n += static_cast<std::size_t>(std::snprintf(text + n, sizeof text - n, ".%0*lld", decimals,
                                                  static_cast<long long>(units - whole * scale)));
    }
    const std::string expected = std::string(text, n) + "Z";
    if (isoTime(stamp, decimals) != expected) {
      ++mismatches;
      ADD_FAILURE() << stamp << " with " << decimals << " decimals: " << isoTime(stamp, decimals) << " vs " << expected;
    }
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(Numbers, FormatsIsoTimesAndDegreesDecimalMinutes) {
  EXPECT_EQ(isoTime(1682906400.0), "2023-05-01T02:00:00Z");
  EXPECT_EQ(isoTime(1682906459.99996, 3), "2023-05-01T02:01:00.000Z");  // rounds into the minute
  EXPECT_EQ(isoTime(1682906400.25, 1), "2023-05-01T02:00:00.3Z");       // an exact half rounds away from zero
  EXPECT_EQ(degreesDecimalMinutes(38.86, true), "38\u00b0 51.6000' N");
  EXPECT_EQ(degreesDecimalMinutes(-121.64, false), "121\u00b0 38.4000' W");
  EXPECT_EQ(degreesDecimalMinutes(10.999999999, true), "11\u00b0 00.0000' N");  // carries into the degrees
  EXPECT_EQ(degreesDecimalMinutes(-0.5, true), "0\u00b0 30.0000' S");
}

}  // namespace
}  // namespace sea_target_geolocation
