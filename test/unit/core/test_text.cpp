// Text from outside: fields copied into outputs only when printable, bad input quoted
// safely in messages, run-time reasons interned.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "sea_target_geolocation/core/text.h"

namespace sea_target_geolocation {
namespace {

TEST(Text, PrintableFieldKeepsAsciiAndWellFormedUtf8Only) {
  EXPECT_EQ(printableField("buoy-7"), "buoy-7");
  EXPECT_EQ(printableField("Bohai \xE6\xB5\xB7"), "Bohai \xE6\xB5\xB7");  // 海: three-byte UTF-8
  EXPECT_EQ(printableField("\xF0\x9F\x9A\xA2"), "\xF0\x9F\x9A\xA2");      // a four-byte character
  EXPECT_EQ(printableField("say \"hi\""), "");          // a quote would break a CSV field
  EXPECT_EQ(printableField(std::string("a\0b", 3)), "");  // NUL of a power-cut tail
  EXPECT_EQ(printableField("tab\there"), "");
  EXPECT_EQ(printableField("\xC0\xAF"), "");            // overlong form of '/'
  EXPECT_EQ(printableField("\xED\xA0\x80"), "");        // a UTF-16 surrogate
  EXPECT_EQ(printableField("\xE6\xB5"), "");            // a character cut short
  EXPECT_EQ(printableField("\x80" "abc"), "");          // a stray continuation byte
  EXPECT_EQ(printableField(std::string(64, 'x')), std::string(64, 'x'));
  EXPECT_EQ(printableField(std::string(65, 'x')), "");  // longer than an id may be
  EXPECT_EQ(printableField("abcdef", 5), "");
}

TEST(Text, QuotedForMessageEscapesControlBytesAndCutsLongText) {
  EXPECT_EQ(quotedForMessage("12.5"), "'12.5'");
  EXPECT_EQ(quotedForMessage("a\"b"), "'a\"b'");  // quotes are fine in a message
  EXPECT_EQ(quotedForMessage(std::string("1\0\r", 3)), "'1\\x00\\x0d'");
  EXPECT_EQ(quotedForMessage("\xE6\xB5\xB7"), "'\\xe6\\xb5\\xb7'");  // bytes, not a terminal's guess
  EXPECT_EQ(quotedForMessage(std::string(50, '9'), 40), "'" + std::string(40, '9') + "…'");
  EXPECT_EQ(quotedForMessage(std::string(40, '9'), 40), "'" + std::string(40, '9') + "'");
}

TEST(Text, InternedTextIsOneStablePointerPerTextAcrossThreads) {
  std::string reason = "column 'u_px': not a number";
  const char* first = internText(reason);
  reason[0] = 'C';  // the caller's buffer changes; the interned copy does not
  EXPECT_STREQ(first, "column 'u_px': not a number");
  EXPECT_EQ(internText("column 'u_px': not a number"), first);
  EXPECT_NE(internText(reason), first);
  std::vector<const char*> seen(8);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < seen.size(); ++i) {
    threads.emplace_back([&seen, i] { seen[i] = internText("the same reason from every thread"); });
  }
  for (auto& t : threads) t.join();
  for (const char* p : seen) EXPECT_EQ(p, seen.front());
}

}  // namespace
}  // namespace sea_target_geolocation
