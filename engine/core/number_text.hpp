#pragma once
// Numbers in messages: the shortest text that reads back as the same double. std::to_string
// prints %f: 2e-9 and 1e-9 both as 0.000000, and 1e308 as 309 digits.
#include <string>

namespace prefpush::engine {

std::string shortest_text(double v);

}  // namespace prefpush::engine
