#pragma once
// Runs the built prefpush binary (path from PREFPUSH_BINARY) as a child process and captures its
// exit code, stdout and stderr.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace prefpush::cli_test {

struct Result {
  int code = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// A child started and not yet waited for: its stdout and stderr go to files.
struct Started {
  pid_t pid = -1;
  std::string out_path, err_path;
};

inline Started start_prefpush(const std::string& command, const std::vector<std::string>& args) {
  char out_path[] = "/tmp/prefpush_cli_out_XXXXXX";
  char err_path[] = "/tmp/prefpush_cli_err_XXXXXX";
  const int out_fd = mkstemp(out_path), err_fd = mkstemp(err_path);
  if (out_fd < 0 || err_fd < 0) return {};
  std::vector<std::string> storage = {PREFPUSH_BINARY, command};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(out_fd, STDOUT_FILENO);
    dup2(err_fd, STDERR_FILENO);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(out_fd);
  close(err_fd);
  return {pid, out_path, err_path};
}

// Waits for the child; its exit code (-1 if it did not exit) and what it printed.
inline Result finish(const Started& s) {
  int status = 0;
  waitpid(s.pid, &status, 0);
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(s.out_path);
  r.err = slurp(s.err_path);
  unlink(s.out_path.c_str());
  unlink(s.err_path.c_str());
  return r;
}

inline Result run_prefpush(const std::string& command, const std::vector<std::string>& args) {
  const Started s = start_prefpush(command, args);
  if (s.pid < 0) return {};
  return finish(s);
}

inline int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

}  // namespace prefpush::cli_test
