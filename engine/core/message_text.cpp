#include "core/message_text.hpp"

#include <cstdio>
#include <cstdlib>

namespace prefpush::engine {

std::string shortest_text(double v) {
  char buf[32];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace prefpush::engine
