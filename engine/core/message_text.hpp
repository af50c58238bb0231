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

}  // namespace prefpush::engine
