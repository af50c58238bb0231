// Placeholder until the bench command lands (replaced in this session's work).
#include <iostream>

#include "cli/commands.hpp"

namespace prefpush::cli {
int run_bench(int, char**) {
  std::cerr << "prefpush bench: not built yet\n";
  return 1;
}
}  // namespace prefpush::cli
