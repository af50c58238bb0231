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

// A C1 control (U+0080-U+009F), a line or paragraph separator (U+2028, U+2029), a mark that
// turns the direction of the text around it (U+061C, U+200E, U+200F, U+202A-U+202E,
// U+2066-U+2069) or an invisible space (U+200B, U+2060, U+FEFF): unseen in a name, and a
// right-to-left override or a zero-width space makes one name read as another ("ad\u200Bmin").
// The joiners U+200C and U+200D stay: scripts and emoji need them. (Not in has_control_character,
// which Space::check of stored campaigns uses too.)
inline bool has_invisible_control(std::string_view text) {
  auto at = [&](std::size_t i) {
    return i < text.size() ? static_cast<unsigned char>(text[i]) : 0;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned a = at(i), b = at(i + 1), c = at(i + 2);
    if (a == 0xC2 && b >= 0x80 && b <= 0x9F) return true;
    if (a == 0xD8 && b == 0x9C) return true;
    if (a == 0xE2 && b == 0x80 && (c == 0x8B || c == 0x8E || c == 0x8F || (c >= 0xA8 && c <= 0xAE)))
      return true;
    if (a == 0xE2 && b == 0x81 && (c == 0xA0 || (c >= 0xA6 && c <= 0xA9))) return true;
    if (a == 0xEF && b == 0xBB && c == 0xBF) return true;
  }
  return false;
}

// Nothing but spaces: ASCII ones, and U+00A0, U+1680, U+2000-U+200A, U+202F, U+205F, U+3000.
inline bool is_blank(std::string_view text) {
  for (std::size_t i = 0; i < text.size();) {
    const auto at = [&](std::size_t k) {
      return i + k < text.size() ? static_cast<unsigned char>(text[i + k]) : 0u;
    };
    const unsigned a = at(0), b = at(1), c = at(2);
    std::size_t n = 0;
    if (a == ' ')
      n = 1;
    else if (a == 0xC2 && b == 0xA0)
      n = 2;
    else if (a == 0xE1 && b == 0x9A && c == 0x80)
      n = 3;
    else if (a == 0xE2 && b == 0x80 && (c <= 0x8A || c == 0xAF))
      n = 3;
    else if (a == 0xE2 && b == 0x81 && c == 0x9F)
      n = 3;
    else if (a == 0xE3 && b == 0x80 && c == 0x80)
      n = 3;
    if (n == 0) return false;
    i += n;
  }
  return true;
}

}  // namespace prefpush::engine
