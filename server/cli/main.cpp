// prefpush: one CLI11 parser for every subcommand (commands.hpp).
#include <exception>
#include <iostream>
#include <string>

#include "cli/commands.hpp"

namespace {

// Prints text and flushes: a result (or help) printed to a full disk or a closed stdout is lost,
// so that is said and the exit status is not 0.
int printed(const std::string& text, const std::string& command, int code = 0) {
  std::cout << text;
  if (std::cout.flush()) return code;
  std::cerr << "prefpush " << command << ": cannot write standard output\n";
  return code == 0 ? 1 : code;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace prefpush::cli;
  CLI::App app{"Tunes a robot pusher controller from an expert's pairwise preferences.",
               "prefpush"};
  app.formatter(std::make_shared<UsageFormatter>("<command> [options]"));
  app.set_help_flag("-h,--help", "print this help; 'prefpush <command> --help' for a command");
  app.require_subcommand(1, 1);
  const Run serve = add_serve(app);
  const Run simulate = add_simulate(app);
  const Run bench = add_bench(app);
  const Run analyse = add_analyse(app);
  const Run learn_cost = add_learn_cost(app);
  const Run runner = add_runner(app);
  if (argc >= 2 && std::string(argv[1]) == "help") {
    // "prefpush help bench" is "prefpush bench --help".
    if (argc > 3) return usage_error("", "help: one command at most");
    const std::string about = argc == 3 ? argv[2] : "";
    std::string text;
    if (about.empty() || about == "-h" || about == "--help") text = app.help();
    for (const CLI::App* sub : app.get_subcommands({}))
      if (sub->get_name() == about) text = sub->help("prefpush");
    if (text.empty()) return usage_error("", "help: unknown command '" + about + "'");
    return printed(text, "help");
  }
  std::string command;
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    return printed(app.help(), "help");
  } catch (const CLI::ParseError& e) {
    const auto chosen = app.get_subcommands();
    // CLI11 checks required flags before it names an unknown one: "simulate -t 1,2,3,4" said
    // only "--tau is required" (a CLI review).
    if (!chosen.empty() && dynamic_cast<const CLI::RequiredError*>(&e) &&
        !chosen.front()->remaining().empty())
      return usage_error(chosen.front()->get_name(),
                         "unknown option '" + chosen.front()->remaining().front() + "'");
    if (!chosen.empty()) return usage_error(chosen.front()->get_name(), e.what());
    if (argc < 2) {
      std::cerr << app.help();
      return 2;
    }
    // An option before any command: CLI11 says only that a subcommand is required.
    return usage_error("", std::string(argv[1]).rfind('-', 0) == 0
                               ? "unknown option '" + std::string(argv[1]) +
                                     "': the command comes first (serve, simulate, bench, "
                                     "analyse, learn-cost, runner)"
                               : "unknown command '" + std::string(argv[1]) + "'");
  }
  command = app.get_subcommands().front()->get_name();
  int code = 1;
  try {
    if (command == "serve")
      code = serve();
    else if (command == "simulate")
      code = simulate();
    else if (command == "analyse")
      code = analyse();
    else if (command == "learn-cost")
      code = learn_cost();
    else if (command == "runner")
      code = runner();
    else
      code = bench();
  } catch (const std::exception& e) {
    std::cerr << "prefpush " << command << ": " << e.what() << "\n";
    return 1;
  }
  // serve prints only its banner, and says at start when it is lost; its exit status is the
  // server's.
  return command == "serve" ? code : printed("", command, code);
}
