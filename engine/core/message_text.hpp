#pragma once
// Text that goes into messages (exceptions, HTTP errors, CLI errors).
#include <algorithm>
#include <string>
#include <string_view>

namespace prefpush::engine {

// The shortest text that reads back as the same double. std::to_string prints %f: 2e-9 and
// 1e-9 both as 0.000000, and 1e308 as 309 digits.
std::string shortest_text(double v);

// A client's text in a message: cut before a NUL (what() is a C string) and after at most
// max_bytes, on a UTF-8 character boundary, with "..." where it was cut. (Inline: header-only
// users such as json/strict_json.hpp need no library for it.)
inline std::string excerpt(std::string_view text, std::size_t max_bytes = 64) {
  std::size_t end = std::min(text.find('\0'), text.size());
  if (end > max_bytes) {
    end = max_bytes;
    // Back off over continuation bytes (10xxxxxx) to the start of the character cut through.
    while (end > 0 && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80) --end;
  }
  std::string out(text.substr(0, end));
  if (end < text.size()) out += "...";
  return out;
}

// A tab, a line break, any other C0 control or DEL: what a name shown on one line may not hold.
inline bool has_control_character(std::string_view text) {
  for (const char ch : text)
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) return true;
  return false;
}

// The code point at text[i] and its length in bytes. Names reach it as valid UTF-8 (the JSON
// parser refuses any other); a byte that starts no sequence is read as itself, one byte long.
inline char32_t code_point_at(std::string_view text, std::size_t i, std::size_t& length) {
  const auto byte = [&](std::size_t k) {
    return i + k < text.size() ? static_cast<unsigned char>(text[i + k]) : 0u;
  };
  const unsigned a = byte(0);
  length = a >= 0xF0 && a < 0xF8 ? 4 : a >= 0xE0 ? 3 : a >= 0xC0 ? 2 : 1;
  if (length == 1 || i + length > text.size()) return length = 1, a;
  char32_t c = a & (0x7F >> length);
  for (std::size_t k = 1; k < length; ++k) c = (c << 6) | (byte(k) & 0x3F);
  return c;
}

// Unseen, and makes one name read as another: a C1 control (U+0080-U+009F), a line or paragraph
// separator (U+2028, U+2029), a mark that turns the direction of the text around it (U+061C,
// U+200E, U+200F, U+202A-U+202E, U+2066-U+2069), an invisible space, hyphen or operator (U+00AD,
// U+034F, U+180E, U+200B, U+2060-U+2064, U+FEFF), a deprecated format control (U+206A-U+206F) or
// an annotation mark (U+FFF9-U+FFFB): "ad\u200Bmin" and "orc\u00AD" look like "admin" and
// "orc". The joiners U+200C and U+200D, variation selectors and tags stay: scripts, emoji and
// flags need them. (Not in has_control_character, which Space::check of stored campaigns uses.)
inline bool is_invisible_control(char32_t c) {
  return (c >= 0x80 && c <= 0x9F) || c == 0xAD || c == 0x34F || c == 0x61C || c == 0x180E ||
         c == 0x200B || c == 0x200E || c == 0x200F || (c >= 0x2028 && c <= 0x202E) ||
         (c >= 0x2060 && c <= 0x2064) || (c >= 0x2066 && c <= 0x206F) || c == 0xFEFF ||
         (c >= 0xFFF9 && c <= 0xFFFB);
}

inline bool has_invisible_control(std::string_view text) {
  for (std::size_t i = 0, n = 0; i < text.size(); i += n)
    if (is_invisible_control(code_point_at(text, i, n))) return true;
  return false;
}

// Nothing a reader sees: spaces of any width (ASCII, U+00A0, U+1680, U+2000-U+200A, U+202F,
// U+205F, U+3000), Hangul fillers (U+115F, U+1160, U+3164, U+FFA0), the blank braille pattern
// (U+2800), and the marks that only join or vary what is beside them (U+200C, U+200D, variation
// selectors, tags).
inline bool is_blank(std::string_view text) {
  for (std::size_t i = 0, n = 0; i < text.size(); i += n) {
    const char32_t c = code_point_at(text, i, n);
    const bool unseen = c == ' ' || c == 0xA0 || c == 0x1680 || (c >= 0x2000 && c <= 0x200A) ||
                        c == 0x202F || c == 0x205F || c == 0x3000 || c == 0x115F || c == 0x1160 ||
                        c == 0x3164 || c == 0xFFA0 || c == 0x2800 || c == 0x200C || c == 0x200D ||
                        (c >= 0xFE00 && c <= 0xFE0F) || (c >= 0xE0000 && c <= 0xE01EF);
    if (!unseen) return false;
  }
  return true;
}

}  // namespace prefpush::engine
