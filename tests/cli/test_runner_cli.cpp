// prefpush runner: bad arguments are refused before anything starts, each naming its flag.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli_process.hpp"

namespace prefpush {
namespace {

using cli_test::run_prefpush;

TEST(RunnerCli, BadArgumentsNameTheirFlag) {
  // Refused before the token file is read (it does not exist here): the message names the flag.
  const std::vector<std::string> base = {"--url", "http://127.0.0.1:9", "--token-file",
                                         "/nonexistent/token", "--fake-rig"};
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      // Negative weights stored negative costs; an empty campaign served every campaign and
      // empty weights were the defaults (a CLI review found the three).
      {{"--weights", "-1,-1,-1"}, "--weights"}, {{"--weights", "1,nan,1"}, "--weights"},
      {{"--weights", ""}, "--weights"},         {{"--campaign", ""}, "--campaign"},
      {{"--campaign", "0"}, "--campaign"},      {{"--attempts", "0"}, "--attempts"},
  };
  for (const auto& [extra, flag] : cases) {
    std::vector<std::string> args = base;
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = run_prefpush("runner", args);
    EXPECT_EQ(r.code, 2) << extra[0] << " " << extra[1] << ": " << r.err;
    EXPECT_EQ(cli_test::lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(flag), std::string::npos) << extra[1] << ": " << r.err;
  }
}

}  // namespace
}  // namespace prefpush
