// Labels for JSON and HTML: valid UTF-8 is kept byte for byte, and every byte that is not
// part of a valid sequence is read as Latin-1 (hand-derived: 0xE9 is U+00E9, "é", encoded
// C3 A9), so the output is always valid UTF-8 and ASCII never changes.
#include "mocap/io/utf8.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "portable_random.h"

namespace mocap {
namespace {

TEST(Utf8, ValidTextIsKept) {
  for (const std::string s :
       {"", "LASI", "genou1_NewMarker21", "\xC3\xA9paule", "\xE2\x82\xAC", "\xF0\x9F\x98\x80"}) {
    EXPECT_TRUE(IsValidUtf8(s)) << s;
    EXPECT_EQ(ToUtf8(s), s);
  }
}

TEST(Utf8, OtherBytesAreReadAsLatin1) {
  EXPECT_FALSE(IsValidUtf8("\xE9paule"));
  EXPECT_EQ(ToUtf8("\xE9paule"), "\xC3\xA9paule");                // é
  EXPECT_EQ(ToUtf8("A\xFF"), "A\xC3\xBF");                        // ÿ
  EXPECT_EQ(ToUtf8("\xC3"), "\xC3\x83");                          // a lone lead byte: Ã
  EXPECT_EQ(ToUtf8("\xED\xA0\x80"), "\xC3\xAD\xC2\xA0\xC2\x80");  // a surrogate is not UTF-8
  EXPECT_EQ(ToUtf8("\xC0\xAF"), "\xC3\x80\xC2\xAF");              // nor an overlong '/'
}

TEST(Utf8, AnyBytesBecomeValidUtf8) {
  std::mt19937_64 rng(31);
  testing::PortableUniform byte(0.0, 256.0);
  for (int i = 0; i < 2000; ++i) {
    std::string s;
    for (int j = 0; j < 12; ++j) s += static_cast<char>(static_cast<int>(byte(rng)));
    const std::string u = ToUtf8(s);
    EXPECT_TRUE(IsValidUtf8(u));
    EXPECT_EQ(ToUtf8(u), u);  // idempotent
  }
}

}  // namespace
}  // namespace mocap
