// Placeholder until the simulate command lands (replaced in this session's work).
#include <iostream>

#include "cli/commands.hpp"

namespace prefpush::cli {
int run_simulate(int, char**) {
  std::cerr << "prefpush simulate: not built yet\n";
  return 1;
}
}  // namespace prefpush::cli
