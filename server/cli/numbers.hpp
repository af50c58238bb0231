#pragma once
// The one way the command line reads numbers: the whole text must be the number (no spaces, no
// trailing characters, no leading '+'), doubles must be finite, integers in range. Errors are
// std::invalid_argument naming the flag, e.g. "--seeds: 'two' is not an integer".
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "text/whole_number.hpp"

namespace prefpush::cli {

inline double parse_number(std::string_view text, const std::string& flag) {
  double value = 0;
  const std::errc why = text::parse_whole_or_why(text, value);
  if (why == std::errc::result_out_of_range)
    throw std::invalid_argument(flag + ": '" + std::string(text) +
                                "' is too large or too small for a double");
  if (why != std::errc())
    throw std::invalid_argument(flag + ": '" + std::string(text) + "' is not a number");
  if (!std::isfinite(value))
    throw std::invalid_argument(flag + ": '" + std::string(text) + "' is not finite");
  return value;
}

template <class Int>
Int parse_integer(std::string_view text, const std::string& flag,
                  Int lo = std::numeric_limits<Int>::min(),
                  Int hi = std::numeric_limits<Int>::max()) {
  Int value = 0;
  const std::errc why = text::parse_whole_or_why(text, value);
  if (why != std::errc() && why != std::errc::result_out_of_range)
    throw std::invalid_argument(flag + ": '" + std::string(text) + "' is not an integer" +
                                (std::is_unsigned_v<Int> ? " >= 0" : ""));
  // Without a range of the caller's, the type's limits are no rule of the flag's: the command's
  // own check names the real range of a value that fits (--iters: [0, 1000], not int's).
  const bool own_range =
      lo != std::numeric_limits<Int>::min() || hi != std::numeric_limits<Int>::max();
  if (why == std::errc::result_out_of_range && !own_range)
    throw std::invalid_argument(flag + ": '" + std::string(text) + "' is too " +
                                (text.starts_with('-') ? "small" : "large"));
  if (why == std::errc::result_out_of_range || value < lo || value > hi)
    throw std::invalid_argument(flag + ": an integer in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "], got " + std::string(text));
  return value;
}

// Exactly count comma-separated numbers.
inline std::vector<double> parse_numbers(std::string_view text, std::size_t count,
                                         const std::string& flag) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    values.push_back(parse_number(
        text.substr(start, comma == std::string_view::npos ? comma : comma - start), flag));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (values.size() != count)
    throw std::invalid_argument(flag + ": expected " + std::to_string(count) +
                                " comma-separated numbers, got " + std::to_string(values.size()));
  return values;
}

}  // namespace prefpush::cli
