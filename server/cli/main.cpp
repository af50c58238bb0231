#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "cli/commands.hpp"

namespace {
constexpr const char* kUsage =
    "usage: prefpush <command> [options]\n"
    "commands:\n"
    "  serve      run the HTTP server and web UI (the main job)\n"
    "  simulate   simulate one push of the pusher-slider and print it as JSON\n"
    "  bench      compare methods on a simulated oracle (JSON result)\n"
    "run 'prefpush <command> --help' for the options of a command\n";
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string cmd = argv[1];
  try {
    if (cmd == "simulate") return prefpush::cli::run_simulate(argc - 1, argv + 1);
    if (cmd == "bench") return prefpush::cli::run_bench(argc - 1, argv + 1);
    if (cmd == "serve") return prefpush::cli::run_serve(argc - 1, argv + 1);
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      std::cout << kUsage;
      return 0;
    }
  } catch (const std::exception& e) {
    std::cerr << "prefpush " << cmd << ": " << e.what() << "\n";
    return 1;
  }
  std::cerr << "prefpush: unknown command '" << cmd << "'\n" << kUsage;
  return 2;
}
