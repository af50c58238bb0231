// Placeholder until the serve command lands (replaced in this session's work).
#include <iostream>

#include "cli/commands.hpp"

namespace prefpush::cli {
int run_serve(int, char**) {
  std::cerr << "prefpush serve: not built yet\n";
  return 1;
}
}  // namespace prefpush::cli
