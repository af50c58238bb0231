// The one way a subcommand refuses bad input: one line on stderr naming the command, exit 2.
#include <iostream>
#include <string>

#include "cli/commands.hpp"

namespace prefpush::cli {

int usage_error(const std::string& command, const std::string& message) {
  const std::string who = command.empty() ? "prefpush" : "prefpush " + command;
  std::string line = message;
  for (char& c : line)
    if (c == '\n') c = ' ';
  while (!line.empty() && line.back() == ' ') line.pop_back();
  std::cerr << who << ": " << line << " (see " << who << " --help)\n";
  return 2;
}

}  // namespace prefpush::cli
