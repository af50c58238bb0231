// prefpush runner: bad arguments are refused before anything starts, each naming its flag.
#include <httplib.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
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

// Pointed at a web server that is not prefpush, the runner printed nlohmann's "cannot use value()
// with discarded" (a CLI review); now it says what it got.
TEST(RunnerCli, AnotherServerAtTheUrlIsNamedAsSuch) {
  httplib::Server web;
  web.Get(".*", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("<html>a printer</html>", "text/html");
  });
  const int port = web.bind_to_any_port("127.0.0.1");
  ASSERT_GT(port, 0);
  std::thread serving([&] { web.listen_after_bind(); });
  const std::string token = "/tmp/prefpush-runner-cli-token-" + std::to_string(port);
  std::ofstream(token) << "pp_0123456789abcdef0123456789abcdef\n";
  const auto r = run_prefpush("runner", {"--url", "http://127.0.0.1:" + std::to_string(port),
                                         "--token-file", token, "--fake-rig", "--max-pushes", "1"});
  web.stop();
  serving.join();
  std::remove(token.c_str());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("is not a JSON object; is --url a prefpush server?"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace prefpush
