#pragma once
// The one way text becomes a number here (CLI flags, query values, headers): the whole text must
// be the number, in decimal (std::from_chars: no leading '+' or space, no hex, nothing after it).
// std::stod and std::stoull took "0x10" as 16 and "-1" as 2^64 - 1.
#include <charconv>
#include <string_view>
#include <system_error>

namespace prefpush::text {

template <class T>
bool parse_whole(std::string_view text, T& out) {
  const char* last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(text.data(), last, out);
  return !text.empty() && ec == std::errc() && end == last;
}

}  // namespace prefpush::text
