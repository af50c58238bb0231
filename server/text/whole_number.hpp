#pragma once
// The one way text becomes a number here (CLI flags, query values, headers): the whole text must
// be the number, in decimal (std::from_chars: no leading '+' or space, no hex, nothing after it).
// std::stod and std::stoull took "0x10" as 16 and "-1" as 2^64 - 1.
#include <charconv>
#include <string_view>
#include <system_error>

namespace prefpush::text {

// std::errc() when the whole text is the number; result_out_of_range when it is a number too
// large (or, for a double, too close to 0) for T; invalid_argument otherwise.
template <class T>
std::errc parse_whole_or_why(std::string_view text, T& out) {
  const char* last = text.data() + text.size();
  const auto [end, ec] = std::from_chars(text.data(), last, out);
  if (text.empty() || end != last) return std::errc::invalid_argument;
  return ec;
}

template <class T>
bool parse_whole(std::string_view text, T& out) {
  return parse_whole_or_why(text, out) == std::errc();
}

}  // namespace prefpush::text
