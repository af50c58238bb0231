// One parser for every subcommand (issue 9, item 6): `--help` of each lists all its flags on
// stdout with exit 0; bad input is one line "prefpush CMD: ..." on stderr with exit 2; numbers
// are read the same strict way by every command.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "cli_process.hpp"

namespace prefpush {
namespace {

using cli_test::lines;
using cli_test::Result;

TEST(HelpCli, EveryCommandHasHelpListingItsFlags) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> commands = {
      {"serve",
       {"--db", "--host", "--port", "--web", "--tls-cert", "--tls-key", "--insecure",
        "--admin-token-file", "--http-threads", "--max-connections", "--workers", "--log"}},
      {"simulate",
       {"--tau", "--seed", "--noiseless", "--mu-p", "--weights", "--exact-pd", "--allow-outside"}},
      {"bench",
       {"--problem", "--methods", "--seeds", "--init", "--iters", "--json", "--report", "--jobs",
        "--oracle-noise", "--options", "--oracle", "--oracle-flip"}},
      {"analyse",
       {"--db", "--campaign", "--weights", "--folds", "--experts", "--json", "--report",
        "--bo-budget", "--bo-seeds", "--bo-method"}},
      {"learn-cost", {"--db", "--campaign", "--experts", "--out"}},
  };
  for (const auto& [command, flags] : commands) {
    for (const std::string help : {"--help", "-h"}) {
      const Result r = cli_test::run_prefpush(command, {help});
      EXPECT_EQ(r.code, 0) << command;
      EXPECT_TRUE(r.err.empty()) << command << ": " << r.err;
      EXPECT_EQ(r.out.rfind("usage: prefpush " + command, 0), 0u) << r.out;
      for (const auto& f : flags)
        EXPECT_NE(r.out.find(f), std::string::npos) << command << " " << f;
    }
  }
  const Result top = cli_test::run_prefpush("--help", {});
  EXPECT_EQ(top.code, 0);
  for (const char* c : {"serve", "simulate", "bench", "analyse", "learn-cost"})
    EXPECT_NE(top.out.find(c), std::string::npos) << top.out;
}

// "prefpush help bench" was "--problem is required" with exit 2 (a CLI review).
TEST(HelpCli, HelpWithACommandIsThatCommandsHelp) {
  for (const char* command : {"serve", "simulate", "bench", "analyse", "learn-cost", "runner"}) {
    const Result via_help = cli_test::run_prefpush("help", {command});
    const Result direct = cli_test::run_prefpush(command, {"--help"});
    EXPECT_EQ(via_help.code, 0) << command << ": " << via_help.err;
    EXPECT_EQ(via_help.out, direct.out) << command;
  }
  const Result unknown = cli_test::run_prefpush("help", {"nope"});
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("unknown command 'nope'"), std::string::npos) << unknown.err;
  // A review: "help bench extra" named bench unknown, and "help -h" was an unknown command.
  const Result extra = cli_test::run_prefpush("help", {"bench", "extra"});
  EXPECT_EQ(extra.code, 2);
  EXPECT_NE(extra.err.find("help: one command at most"), std::string::npos) << extra.err;
  const Result dash = cli_test::run_prefpush("help", {"-h"});
  EXPECT_EQ(dash.code, 0) << dash.err;
  EXPECT_EQ(dash.out, cli_test::run_prefpush("--help", {}).out);
}

// A result printed to a full disk or a closed stdout was lost with exit 0 (a CLI review).
TEST(HelpCli, AResultThatCannotBeWrittenIsAFailure) {
  const std::string bin = PREFPUSH_BINARY;
  for (const std::string to : {"> /dev/full", ">&-"})
    for (const auto& [args, who] : std::vector<std::pair<std::string, std::string>>{
             {"simulate --tau 2,2,1,1 --noiseless", "simulate"},
             {"bench --help", "help"},
             {"help bench", "help"}}) {
      const std::string err = "/tmp/prefpush-help-cli-err-" + std::to_string(::getpid());
      const int status = std::system((bin + " " + args + " " + to + " 2>" + err).c_str());
      ASSERT_TRUE(WIFEXITED(status)) << args << to;
      EXPECT_EQ(WEXITSTATUS(status), 1) << args << to;
      EXPECT_NE(cli_test::slurp(err).find("prefpush " + who + ": cannot write standard output"),
                std::string::npos)
          << args << to << ": " << cli_test::slurp(err);
      std::remove(err.c_str());
    }
}

// bench --help gives each default, and the defaults it gives are the ones a run without the flag
// uses (before, the help named none of them).
TEST(HelpCli, BenchHelpGivesTheDefaultsARunUses) {
  const Result help = cli_test::run_prefpush("bench", {"--help"});
  ASSERT_EQ(help.code, 0);
  // The default of a flag: the first "(default X)" after the flag's name.
  const auto default_of = [&](const std::string& flag) -> std::string {
    const auto at = help.out.find("  " + flag + " ");
    if (at == std::string::npos) return "";
    std::smatch m;
    const std::string rest = help.out.substr(at);
    return std::regex_search(rest, m, std::regex(R"(\(default ([^)]+)\))")) ? m[1].str() : "";
  };
  for (const char* flag : {"--jobs", "--oracle-noise", "--oracle", "--oracle-flip"})
    EXPECT_FALSE(default_of(flag).empty()) << flag << " has no default in\n" << help.out;
  const Result run =
      cli_test::run_prefpush("bench", {"--problem", "forrester", "--methods", "random"});
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = nlohmann::json::parse(run.out);
  EXPECT_EQ(default_of("--seeds"), std::to_string(j.at("seeds").size()));
  EXPECT_EQ(default_of("--init"), std::to_string(j.at("init").get<int>()));
  EXPECT_EQ(default_of("--iters"), std::to_string(j.at("iters").get<int>()));
  EXPECT_EQ(default_of("--oracle"), j.at("oracle").get<std::string>());
  EXPECT_EQ(std::stod(default_of("--oracle-noise")), j.at("oracle_noise").get<double>());
}

TEST(HelpCli, BadInputIsOneLineAndExitCode2) {
  struct Case {
    std::string command;
    std::vector<std::string> args;
  };
  for (const Case& c : std::vector<Case>{
           {"nope", {}},
           {"serve", {"--port", "80x"}},
           {"serve", {"--port", " 80"}},
           {"serve", {"--port", "70000"}},
           {"serve", {"--workers", "1.5"}},
           {"serve", {"--http-threads", "2"}},
           {"serve", {"--max-connections", "many"}},
           {"serve", {"--log"}},
           {"serve", {"--insecure=yes"}},
           {"serve", {"--db", "a.db", "--db", "b.db"}},
           {"serve", {"extra"}},
           {"bench", {"--problem", "branin", "--methods", "eubo", "--seeds", "2x"}},
           {"bench", {"--problem", "branin", "--methods", "eubo", "--seeds", "+2"}},
           {"bench", {"--problem", "branin", "--methods", "eubo", "--oracle-noise", "inf"}},
           {"bench", {"--problem", "branin", "--methods", "eubo", "--iters", "99999999999"}},
           {"simulate", {"--tau", "1,3.45,0.14,2", "--seed", "+3"}},
       }) {
    const Result r = cli_test::run_prefpush(c.command, c.args);
    std::string shown = c.command;
    for (const auto& a : c.args) shown += " '" + a + "'";
    EXPECT_EQ(r.code, 2) << shown;
    EXPECT_TRUE(r.out.empty()) << shown << ": " << r.out;
    EXPECT_EQ(lines(r.err), 1) << shown << ": " << r.err;
    EXPECT_EQ(r.err.rfind("prefpush", 0), 0u) << shown << ": " << r.err;
  }
}

// What a careless user reads (a CLI review): the flag, and what is wrong with its value. Before,
// 1e400 was "not a number", --mu-p named the field PusherParams.mu_p, and an option before the
// command was "A subcommand is required".
TEST(HelpCli, MessagesNameTheFlagAndWhatIsWrongWithIt) {
  struct Case {
    std::string command;
    std::vector<std::string> args;
    std::string says;
  };
  for (const Case& c : std::vector<Case>{
           {"--bogus", {}, "unknown option '--bogus': the command comes first (serve, simulate,"},
           {"simulate",
            {"--tau", "1,3.45,0.14,1e400"},
            "--tau: '1e400' is too large or too small for a double"},
           {"simulate",
            {"--tau", "1,3.45,0.14,2", "--mu-p", "-0.1"},
            "--mu-p: a friction coefficient in [0, 1], got -0.1"},
           {"bench",
            {"--problem", "branin", "--methods", "eubo", "--iters", "99999999999"},
            "--iters: '99999999999' is too large"},
           // It named int's range, not the flag's: a value that fits gets the real one.
           {"bench",
            {"--problem", "branin", "--methods", "eubo", "--iters", "2000"},
            "--iters: must be in [0, 1000]"},
           // A CLI review: an unknown option was "--tau is required", 1e400 in --options "not
           // valid JSON", and a folder as --db "no database file".
           {"simulate", {"-t", "2,2,1,1"}, "unknown option '-t'"},
           {"bench",
            {"--problem", "branin", "--methods", "random", "--options", "{\"refit_every\": 1e400}"},
            "--options: a number too large for a double"},
           {"analyse", {"--db", "/tmp", "--campaign", "1"}, "--db: '/tmp' is a folder"},
       }) {
    const Result r = cli_test::run_prefpush(c.command, c.args);
    EXPECT_EQ(r.code, 2) << c.command;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << c.command << ": " << r.err;
  }
}

}  // namespace
}  // namespace prefpush
