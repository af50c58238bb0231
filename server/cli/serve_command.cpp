// prefpush serve: the HTTP server with the REST API v1, the web folder and the SQLite store.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "cli/commands.hpp"
#include "app.hpp"
#include "campaign/tokens.hpp"

namespace prefpush::cli {
namespace {

constexpr const char* kUsage =
    "usage: prefpush serve [--db FILE] [--host ADDR] [--port N] [--web DIR]\n"
    "                      [--tls-cert FILE --tls-key FILE] [--insecure]\n"
    "                      [--admin-token-file FILE] [--http-threads N] [--workers N]\n"
    "  --db FILE              SQLite file (default ./prefpush.db; created and migrated)\n"
    "  --host ADDR            listen address (default 127.0.0.1)\n"
    "  --port N               port (default 8080; 0 = any free port, printed)\n"
    "  --web DIR              static web folder (default: $PREFPUSH_WEB, ./web, the source\n"
    "                         tree's web/, or <binary>/../share/prefpush/web)\n"
    "  --tls-cert/--tls-key   serve HTTPS with this PEM certificate and key\n"
    "  --insecure             allow plain HTTP on a non-loopback address (behind a TLS proxy)\n"
    "  --admin-token-file F   use the token in F (first line) as an admin token\n"
    "  --http-threads N       HTTP threads; each open connection or event stream holds one "
    "(64)\n"
    "  --workers N            background model threads (2)\n";

int usage_error(const std::string& msg) {
  std::cerr << "prefpush serve: " << msg << " (see prefpush serve --help)\n";
  return 2;
}

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

std::optional<std::string> find_web_dir() {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("PREFPUSH_WEB")) candidates.emplace_back(env);
  candidates.emplace_back("web");
#ifdef PREFPUSH_SOURCE_WEB_DIR
  candidates.emplace_back(PREFPUSH_SOURCE_WEB_DIR);
#endif
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path() / ".." / "share" / "prefpush" / "web");
  for (const auto& c : candidates)
    if (fs::exists(c / "index.html", ec)) return fs::absolute(c, ec).lexically_normal().string();
  return std::nullopt;
}

// Created with mode 0600, so the content is never readable by others, not even briefly.
bool write_private_file(const std::string& path, const std::string& content) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  const bool ok = fd >= 0 && ::fchmod(fd, 0600) == 0 &&
                  ::write(fd, content.data(), content.size()) ==
                      static_cast<ssize_t>(content.size());
  if (fd >= 0) ::close(fd);
  return ok;
}

bool parse_int(const std::string& s, int lo, int hi, int& out) {
  try {
    std::size_t used = 0;
    const long v = std::stol(s, &used);
    if (used != s.size() || v < lo || v > hi) return false;
    out = static_cast<int>(v);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

int run_serve(int argc, char** argv) {
  AppConfig cfg;
  bool insecure = false;
  std::optional<std::string> admin_token_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    }
    if (a == "--insecure") {
      insecure = true;
      continue;
    }
    if (i + 1 >= argc) return usage_error("missing value after " + a);
    const std::string v = argv[++i];
    if (a == "--db") {
      cfg.db_path = v;
    } else if (a == "--host") {
      cfg.http.host = v;
    } else if (a == "--port") {
      if (!parse_int(v, 0, 65535, cfg.http.port)) return usage_error("--port: not a port: " + v);
    } else if (a == "--web") {
      cfg.http.web_dir = v;
    } else if (a == "--tls-cert") {
      cfg.http.tls_cert = v;
    } else if (a == "--tls-key") {
      cfg.http.tls_key = v;
    } else if (a == "--admin-token-file") {
      admin_token_file = v;
    } else if (a == "--http-threads") {
      if (!parse_int(v, 4, 4096, cfg.http.http_threads))
        return usage_error("--http-threads: an integer in [4, 4096]: " + v);
    } else if (a == "--workers") {
      if (!parse_int(v, 1, 64, cfg.worker_threads))
        return usage_error("--workers: an integer in [1, 64]: " + v);
    } else {
      return usage_error("unknown option " + a);
    }
  }
  if (cfg.http.tls_cert.has_value() != cfg.http.tls_key.has_value())
    return usage_error("--tls-cert and --tls-key go together");
  if (!cfg.http.tls_cert && !is_loopback(cfg.http.host) && !insecure)
    return usage_error("refusing plain HTTP on non-loopback address " + cfg.http.host +
                       ": give --tls-cert/--tls-key, or --insecure behind a TLS reverse proxy");
  if (cfg.http.web_dir && !std::filesystem::is_directory(*cfg.http.web_dir))
    return usage_error("--web: not a directory: " + *cfg.http.web_dir);
  if (!cfg.http.web_dir) cfg.http.web_dir = find_web_dir();
  std::optional<std::string> admin_token;
  if (admin_token_file) {
    if (!std::filesystem::exists(*admin_token_file)) {
      // Created if new (mode 0600, never readable by others, not even briefly).
      const std::string token = campaign::new_token();
      if (!write_private_file(*admin_token_file, token + "\n"))
        return usage_error("--admin-token-file: cannot create " + *admin_token_file);
      std::cout << "prefpush serve: created a new admin token in " << *admin_token_file << "\n";
    }
    std::ifstream f(*admin_token_file);
    std::string line;
    if (!f || !std::getline(f, line))
      return usage_error("--admin-token-file: cannot read " + *admin_token_file);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.size() < 16)
      return usage_error("--admin-token-file: token shorter than 16 characters");
    admin_token = line;
  }

  // SIGINT/SIGTERM end the server in order; block them before any thread starts.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  App app(cfg, backends::default_registry());
  http::HttpServer& server = app.http();
  const auto created = app.services().experts.ensure_admin(admin_token);
  const int port = server.bind();
  const std::string scheme = server.tls() ? "https" : "http";
  const std::string host =
      cfg.http.host.find(':') != std::string::npos ? "[" + cfg.http.host + "]" : cfg.http.host;
  std::string backends;
  for (const auto& b : backends::default_registry().names())
    backends += (backends.empty() ? "" : ", ") + b;
  std::cout << "prefpush serve: listening on " << scheme << "://" << host << ":" << port << "/\n"
            << "  database: " << cfg.db_path << "\n"
            << "  backends: " << backends << "\n"
            << "  web:      "
            << (cfg.http.web_dir ? *cfg.http.web_dir : std::string("(none found; API only)")) << "\n"
            << "  API:      " << scheme << "://" << host << ":" << port << "/api/v1/openapi.json\n";
  const std::string token_file = cfg.db_path + ".admin-token";
  if (admin_token_file) {
    std::cout << "  admin token: the one in " << *admin_token_file << "\n";
  } else if (created) {
    if (!write_private_file(token_file, created->token + "\n"))
      std::cerr << "prefpush serve: cannot write " << token_file << "\n";
    std::cout << "  admin token (created now, shown once; also saved in " << token_file
              << ", mode 0600):\n    " << created->token << "\n";
  } else if (std::filesystem::exists(token_file)) {
    std::cout << "  admin token: in " << token_file << " (created at first start)\n";
  } else {
    std::cout << "  admin token: shown at first start; to set a new one use --admin-token-file\n";
  }
  std::cout.flush();

  std::thread waiter([&app, signals] {
    int sig = 0;
    sigwait(&signals, &sig);
    std::cerr << "prefpush serve: signal " << sig << ", stopping\n";
    app.stop();
  });
  server.listen();
  if (waiter.joinable()) {
    // listen() returned without a signal (socket error): wake the waiter ourselves.
    pthread_kill(waiter.native_handle(), SIGTERM);
    waiter.join();
  }
  app.stop();
  return 0;
}

}  // namespace prefpush::cli
