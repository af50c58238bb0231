#pragma once
// The real `prefpush` binary as a child process, for the tests that need one (the target defines
// PREFPUSH_BINARY): start it, read the port a server prints, wait for its exit, run a shell line.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#ifndef PREFPUSH_BINARY
#error "the test target must define PREFPUSH_BINARY, the path of the prefpush program"
#endif

namespace prefpush::test {

struct Child {
  pid_t pid = -1;
  int port = 0;             // serve: the port of its "listening on http…" line
  std::string first_lines;  // serve: stdout up to that line
};

// Starts `prefpush ARGS`; with `serve`, reads stdout up to the banner's port. Stderr goes to
// `err_file` when one is given. The rest of stdout is drained in the background, so the child
// never blocks on a full pipe.
inline Child start_prefpush(const std::vector<std::string>& args, bool serve,
                            const std::string& err_file = "") {
  int out[2];
  EXPECT_EQ(::pipe(out), 0);
  Child c;
  c.pid = ::fork();
  if (c.pid == 0) {
    ::dup2(out[1], 1);
    ::close(out[0]);
    ::close(out[1]);
    if (!err_file.empty()) {
      const int fd = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      ::dup2(fd, 2);
      ::close(fd);
    }
    std::vector<std::string> all{PREFPUSH_BINARY};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(PREFPUSH_BINARY, argv.data());
    ::_exit(127);
  }
  ::close(out[1]);
  FILE* f = ::fdopen(out[0], "r");
  char line[4096];
  while (serve && std::fgets(line, sizeof line, f)) {
    c.first_lines += line;
    const std::string s = line;
    if (s.find("listening on http") != std::string::npos) {
      c.port = std::stoi(s.substr(s.rfind(':') + 1));
      break;
    }
  }
  std::thread([f] {
    char buf[4096];
    while (std::fgets(buf, sizeof buf, f)) {
    }
    std::fclose(f);
  }).detach();
  return c;
}

// `prefpush serve --port 0 ARGS`.
inline Child start_server(const std::vector<std::string>& args, const std::string& err_file = "") {
  std::vector<std::string> all{"serve", "--port", "0"};
  all.insert(all.end(), args.begin(), args.end());
  return start_prefpush(all, true, err_file);
}

// The exit code, or 128 + the signal that ended it.
inline int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Runs a shell command line and returns its exit code (-1 if it did not exit); stdout into *out.
inline int run_command(const std::string& cmd, std::string* out = nullptr) {
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  char buf[4096];
  std::string s;
  while (std::fgets(buf, sizeof buf, p)) s += buf;
  if (out) *out = s;
  const int st = ::pclose(p);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Ends the children however the test leaves (a failed ASSERT returns early).
struct Reaper {
  std::vector<pid_t> pids;
  ~Reaper() {
    for (pid_t p : pids)
      if (p > 0 && ::kill(p, SIGTERM) == 0) ::waitpid(p, nullptr, 0);
  }
};

}  // namespace prefpush::test
