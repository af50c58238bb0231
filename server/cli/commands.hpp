#pragma once
// Subcommands of the prefpush executable, all on one CLI11 parser (main.cpp). Each add_*
// registers its subcommand and options on the parser and returns the function that runs it once
// the command line is parsed: 0 on success, 2 on bad arguments (after one line on stderr), 1 on
// a runtime failure.
#include <functional>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

namespace prefpush::cli {

using Run = std::function<int()>;

Run add_simulate(CLI::App& parent);
Run add_bench(CLI::App& parent);
Run add_serve(CLI::App& parent);
Run add_analyse(CLI::App& parent);
Run add_learn_cost(CLI::App& parent);
Run add_runner(CLI::App& parent);

// One line "prefpush CMD: MESSAGE (see prefpush CMD --help)" on stderr; returns 2.
int usage_error(const std::string& command, const std::string& message);

// CLI11's help with our synopsis as its first line ("usage: prefpush simulate --tau ...").
class UsageFormatter : public CLI::Formatter {
 public:
  explicit UsageFormatter(std::string synopsis) : synopsis_(std::move(synopsis)) {
    column_width(24);
  }
  std::string make_usage(const CLI::App* app, std::string name) const override {
    return "usage: " + name + " " + synopsis_ + "\n" + app->get_description() + "\n";
  }
  std::string make_description(const CLI::App*) const override { return ""; }

 private:
  std::string synopsis_;
};

// A subcommand with our help format; --help prints it on stdout.
inline CLI::App* add_command(CLI::App& parent, const std::string& name,
                             const std::string& description, const std::string& synopsis) {
  CLI::App* app = parent.add_subcommand(name, description);
  app->formatter(std::make_shared<UsageFormatter>(synopsis));
  app->set_help_flag("-h,--help", "print this help");
  return app;
}

}  // namespace prefpush::cli
