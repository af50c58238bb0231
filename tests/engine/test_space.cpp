// Space::check's and MethodOptions::check's messages give the bounds as they were sent:
// std::to_string printed 2e-9 and 1e-9 both as 0.000000 ("low (0.000000) must be below high
// (0.000000)", an attack probe).
#include <gtest/gtest.h>

#include <string>

#include "core/message_text.hpp"
#include "core/types.hpp"
#include "method_options.hpp"

namespace prefpush::engine {
namespace {

std::string message_of(const Space& s) {
  try {
    s.check();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Space, ReversedBoundsAreNamedAsSent) {
  Space s;
  s.params.push_back({"x", 2e-9, 1e-9, ""});
  EXPECT_NE(message_of(s).find("low (2e-09) must be below high (1e-09)"), std::string::npos)
      << message_of(s);
  s.params[0] = {"x", 0.1, 0.1, ""};
  EXPECT_NE(message_of(s).find("low (0.1) must be below high (0.1)"), std::string::npos)
      << message_of(s);
  s.params[0] = {"x", 1.0000000000000002, 1.0, ""};  // differs in the 17th digit
  EXPECT_NE(message_of(s).find("low (1.0000000000000002)"), std::string::npos) << message_of(s);
  s.params[0] = {"x", 0.0, 1.0, ""};
  EXPECT_EQ(message_of(s), "");
}

// A point outside the box: 1e308 was printed in 309 digits, -1e-300 as -0.000000.
TEST(Space, APointOutsideIsNamedAsSent) {
  Space s;
  s.params.push_back({"tau_x", 1.0, 4.0, ""});
  auto message = [&](double v) {
    try {
      s.check_point(Eigen::VectorXd::Constant(1, v), "at");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(1e308), "at: tau_x = 1e+308 is outside [1, 4]");
  EXPECT_EQ(message(-1e-300), "at: tau_x = -1e-300 is outside [1, 4]");
  EXPECT_EQ(message(2.5), "");
}

TEST(MethodOptionsCheck, ANumberOutOfRangeIsNamedAsSent) {
  MethodOptions o;
  o.tie_threshold = 1e308;
  try {
    o.check();
    FAIL() << "1e308 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("options.tie_threshold = 1e+308: "), std::string::npos)
        << e.what();
  }
}

// A client's text in a message: cut at 64 bytes on a character boundary (a cut through "é" gave
// a replacement character) and before a NUL.
TEST(MessageText, AnExcerptIsCutOnACharacterBoundaryAndBeforeANul) {
  EXPECT_EQ(excerpt("short"), "short");
  EXPECT_EQ(excerpt(std::string(64, 'k')), std::string(64, 'k'));
  EXPECT_EQ(excerpt(std::string(65, 'k')), std::string(64, 'k') + "...");
  EXPECT_EQ(excerpt(std::string(63, 'k') + "\xc3\xa9x"), std::string(63, 'k') + "...");
  EXPECT_EQ(excerpt(std::string(62, 'k') + "\xc3\xa9x"), std::string(62, 'k') + "\xc3\xa9...");
  EXPECT_EQ(excerpt(std::string("ab\0cd", 5)), "ab...");
  EXPECT_EQ(excerpt(std::string("\0", 1)), "...");
  EXPECT_TRUE(has_control_character("a\tb"));
  EXPECT_TRUE(has_control_character("\x7f"));
  EXPECT_FALSE(has_control_character("Zo\xc3\xab \xe2\x9c\x93"));
}

}  // namespace
}  // namespace prefpush::engine

// Each of the invisible controls by its code point against its UTF-8 bytes, and their neighbours,
// which are text (the C1 range ends at U+009F; U+00A0 is a space; U+202F a narrow space; U+200C
// and U+200D join letters and emoji).
TEST(MessageText, InvisibleControlsAreFoundByCodePoint) {
  auto utf8 = [](char32_t c) {
    std::string s;
    if (c < 0x800) {
      s += static_cast<char>(0xC0 | (c >> 6));
    } else if (c < 0x10000) {
      s += static_cast<char>(0xE0 | (c >> 12));
      s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    } else {
      s += static_cast<char>(0xF0 | (c >> 18));
      s += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
      s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    }
    s += static_cast<char>(0x80 | (c & 0x3F));
    return "x" + s + "y";
  };
  for (char32_t c = 0x80; c <= 0x9F; ++c)
    EXPECT_TRUE(prefpush::engine::has_invisible_control(utf8(c)));
  // A soft hyphen, a combining grapheme joiner, the Mongolian vowel separator, invisible operators,
  // deprecated format controls and annotation marks too (an attack probe: "orc\u00AD" beside
  // "orc").
  for (char32_t c :
       {0x00AD, 0x034F, 0x061C, 0x180E, 0x200B, 0x200E, 0x200F, 0x2028, 0x2029, 0x202A, 0x202B,
        0x202C, 0x202D, 0x202E, 0x2060, 0x2061, 0x2062, 0x2063, 0x2064, 0x2066, 0x2067, 0x2068,
        0x2069, 0x206A, 0x206B, 0x206C, 0x206D, 0x206E, 0x206F, 0xFEFF, 0xFFF9, 0xFFFA, 0xFFFB})
    EXPECT_TRUE(prefpush::engine::has_invisible_control(utf8(c)))
        << std::hex << static_cast<unsigned>(c);
  for (char32_t c : {0xA0,   0xAC,   0xAE,   0xE9,   0x034E, 0x0350, 0x061B, 0x061D,  0x180D,
                     0x180F, 0x200A, 0x200C, 0x200D, 0x2010, 0x2027, 0x202F, 0x205F,  0x2065,
                     0x2070, 0x05D0, 0xFE0F, 0xFEFE, 0xFF01, 0xFFF8, 0xFFFC, 0x1F600, 0xE0067})
    EXPECT_FALSE(prefpush::engine::has_invisible_control(utf8(c)))
        << std::hex << static_cast<unsigned>(c);
  EXPECT_FALSE(prefpush::engine::has_invisible_control("Zoë ✓"));
}

// Blank: spaces alone, of any width, and what shows nothing on its own: Hangul fillers, the blank
// braille pattern, joiners, variation selectors and tags (an attack probe named experts
// "\u3164\u3164" and "\u2800"). A letter among them is not blank.
TEST(MessageText, ANameOfSpacesOfAnyWidthIsBlank) {
  using prefpush::engine::is_blank;
  EXPECT_TRUE(is_blank(""));
  EXPECT_TRUE(is_blank("   "));
  EXPECT_TRUE(is_blank("\u00A0\u1680\u2000\u200A\u202F\u205F\u3000 "));
  for (const char* blank : {"\u3164\u3164", "\u115F", "\u1160", "\uFFA0", "\u2800", "\u200C\u200D",
                            "\uFE0F", "\U000E0020", "\U000E0100", "\u3164 \u00A0"})
    EXPECT_TRUE(is_blank(blank)) << blank;
  for (const char* not_blank : {" a ", "\u00A0x", "\u200B", "\u2010", "\u3001", "\u00A1", "\u2801",
                                "\u3165", "\U0001F600", "\u200D\U0001F600", "\u00E9"})
    EXPECT_FALSE(is_blank(not_blank)) << not_blank;
}
