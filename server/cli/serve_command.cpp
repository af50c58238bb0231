// prefpush serve: the HTTP server with the REST API v1, the web folder and the SQLite store.
#include <arpa/inet.h>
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

#include "app.hpp"
#include "campaign/tokens.hpp"
#include "cli/commands.hpp"
#include "cli/numbers.hpp"
#include "cli/output_files.hpp"
#include "cli/rig_option.hpp"
#include "cli/stop_signals.hpp"
#include "store/store.hpp"

namespace prefpush::cli {
namespace {

// An address, not a name that starts like one: "127.x.example.com" may resolve anywhere.
bool is_loopback(const std::string& host) {
  in_addr v4{};
  if (::inet_pton(AF_INET, host.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  return host == "localhost" || host == "::1";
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
  const bool ok =
      fd >= 0 && ::fchmod(fd, 0600) == 0 &&
      ::write(fd, content.data(), content.size()) == static_cast<ssize_t>(content.size());
  if (fd >= 0) ::close(fd);
  return ok;
}

struct ServeOptions {
  AppConfig cfg;
  std::string port = "8080", http_threads = "64", workers = "2", max_connections = "512",
              max_connections_per_peer = "256";
  std::optional<std::string> admin_token_file;
  bool insecure = false;
  std::optional<std::string> rig_file;
  bool fake_rig = false;
};

int run_serve(ServeOptions& opt);

}  // namespace

Run add_serve(CLI::App& parent) {
  CLI::App* app =
      add_command(parent, "serve", "Runs the HTTP server with the REST API v1 and the web UI.",
                  "[--db FILE] [--host ADDR] [--port N] [--web DIR] [options]");
  auto opt = std::make_shared<ServeOptions>();
  AppConfig& cfg = opt->cfg;
  app->add_option("--db", cfg.db_path, "SQLite file (default ./prefpush.db; created and migrated)")
      ->type_name("FILE");
  app->add_option("--host", cfg.http.host, "listen address (default 127.0.0.1)")->type_name("ADDR");
  app->add_option("--port", opt->port, "port (default 8080; 0 = any free port, printed)")
      ->type_name("N");
  app->add_option("--web", cfg.http.web_dir,
                  "static web folder (default: $PREFPUSH_WEB, ./web, the source tree's web/, or "
                  "<binary>/../share/prefpush/web)")
      ->type_name("DIR");
  app->add_option("--tls-cert", cfg.http.tls_cert,
                  "serve HTTPS with this PEM certificate (and --tls-key)")
      ->type_name("FILE");
  app->add_option("--tls-key", cfg.http.tls_key, "the PEM key of --tls-cert")->type_name("FILE");
  app->add_flag("--insecure", opt->insecure,
                "allow plain HTTP on a non-loopback address (behind a TLS proxy)")
      ->disable_flag_override();
  app->add_option("--admin-token-file", opt->admin_token_file,
                  "use the token in F (first line) as an admin token; F is created with a new "
                  "token if it does not exist")
      ->type_name("F");
  app->add_option("--http-threads", opt->http_threads,
                  "HTTP threads started at once (64); more start as connections need them")
      ->type_name("N");
  app->add_option("--max-connections", opt->max_connections,
                  "open connections at once (512); beyond it 503 at once")
      ->type_name("N");
  app->add_option("--max-connections-per-peer", opt->max_connections_per_peer,
                  "open connections from one address (256); behind a reverse proxy, whose "
                  "address every client has, raise it to --max-connections")
      ->type_name("N");
  app->add_option("--rig", opt->rig_file,
                  "offer backend robot on the cell described by this rig file (JSON: addresses, "
                  "ports, NatNet version, rigid body, transforms, limits; checked at start)")
      ->type_name("FILE");
  app->add_flag("--fake-rig", opt->fake_rig,
                "offer backend robot on loopback fakes started in this process (a fake "
                "OptiTrack server and KUKA RSI robot around a simulated block); with --rig, the "
                "fakes take that file's transforms and limits")
      ->disable_flag_override();
  app->add_option("--workers", opt->workers,
                  "background model threads (2); a robot cell has a thread of its own")
      ->type_name("N");
  app->add_option("--log", cfg.http.access_log,
                  "access log: one line per request and every error cause, appended to FILE "
                  "(default: stderr)")
      ->type_name("FILE");
  return [opt] { return run_serve(*opt); };
}

namespace {

int serve_usage_error(const std::string& msg) {
  return cli::usage_error("serve", msg);
}

int run_serve(ServeOptions& opt) {
  AppConfig& cfg = opt.cfg;
  const bool insecure = opt.insecure;
  const std::optional<std::string>& admin_token_file = opt.admin_token_file;
  try {
    cfg.http.port = parse_integer<int>(opt.port, "--port", 0, 65535);
    cfg.http.http_threads = parse_integer<int>(opt.http_threads, "--http-threads", 4, 4096);
    cfg.http.limits.max_connections =
        parse_integer<int>(opt.max_connections, "--max-connections", 8, 4096);
    cfg.http.limits.max_connections_per_peer =
        parse_integer<int>(opt.max_connections_per_peer, "--max-connections-per-peer", 1, 4096);
    cfg.worker_threads = parse_integer<int>(opt.workers, "--workers", 1, 64);
  } catch (const std::invalid_argument& e) {
    return serve_usage_error(e.what());
  }
  if (!cfg.http.access_log) cfg.http.access_log = "-";
  if (cfg.http.tls_cert.has_value() != cfg.http.tls_key.has_value())
    return serve_usage_error("--tls-cert and --tls-key go together");
  if (!cfg.http.tls_cert && !is_loopback(cfg.http.host) && !insecure)
    return serve_usage_error(
        "refusing plain HTTP on non-loopback address " + cfg.http.host +
        ": give --tls-cert/--tls-key, or --insecure behind a TLS reverse proxy");
  if (cfg.http.web_dir && !std::filesystem::is_directory(*cfg.http.web_dir))
    return serve_usage_error("--web: not a directory: " + *cfg.http.web_dir);
  if (!cfg.http.web_dir) cfg.http.web_dir = find_web_dir();
  // Another program's SQLite file would get prefpush's tables; an empty or new file is created.
  std::error_code ec;
  if (cfg.db_path.empty()) return serve_usage_error("--db: empty file name");
  if (std::filesystem::is_directory(cfg.db_path, ec))
    return serve_usage_error("--db: '" + cfg.db_path + "' is a folder, not a file");
  if (std::filesystem::is_regular_file(cfg.db_path, ec) &&
      std::filesystem::file_size(cfg.db_path, ec) > 0 && !store::holds_prefpush_schema(cfg.db_path))
    return serve_usage_error("--db: '" + cfg.db_path + "' is not a prefpush database");
  // The log is appended to and the token file may be created: neither may be the database.
  for (const auto& [flag, file] :
       {std::pair<std::string, std::string>{"--log", *cfg.http.access_log},
        {"--admin-token-file", admin_token_file.value_or("")}}) {
    if (file.empty() || file == "-") continue;
    if (names_input(file, cfg.db_path))
      return serve_usage_error(flag + " names the file of --db: it would be overwritten");
  }
  if (*cfg.http.access_log != "-" && !writable(*cfg.http.access_log))
    return serve_usage_error("--log: cannot write " + *cfg.http.access_log);
  // SIGINT/SIGTERM end the server in order; blocked before any thread starts (the robot's too).
  StopSignals signals;

  // The rig file is checked before anything starts: a bad file names its key and exits 2.
  std::unique_ptr<backends::RobotBackendEntry> robot;
  try {
    robot = make_robot(opt.rig_file, opt.fake_rig);
  } catch (const std::invalid_argument& e) {
    return serve_usage_error(e.what());
  }
  const std::string rig_line = robot ? describe_robot(*robot, opt.rig_file, opt.fake_rig) : "";
  std::optional<std::string> admin_token;
  if (admin_token_file) {
    if (!std::filesystem::exists(*admin_token_file)) {
      // Created if new (mode 0600, never readable by others, not even briefly).
      if (!write_private_file(*admin_token_file, campaign::new_token() + "\n"))
        return serve_usage_error("--admin-token-file: cannot create " + *admin_token_file);
      std::cout << "prefpush serve: created a new admin token in " << *admin_token_file << "\n";
    }
    std::ifstream f(*admin_token_file);
    std::string line;
    if (!f || !std::getline(f, line))
      return serve_usage_error("--admin-token-file: cannot read " + *admin_token_file);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (line.size() < 16)
      return serve_usage_error("--admin-token-file: token shorter than 16 characters");
    admin_token = line;
  }

  App app(cfg, backends::default_registry(std::move(robot)));
  http::HttpServer& server = app.http();
  // Bind before the admin is created: a first start that cannot listen must not store a token it
  // never shows (the next start would find the admin and no way to learn its token).
  const int port = server.bind();
  const auto created = app.services().experts.ensure_admin(admin_token);
  const std::string scheme = server.tls() ? "https" : "http";
  const std::string host =
      cfg.http.host.find(':') != std::string::npos ? "[" + cfg.http.host + "]" : cfg.http.host;
  std::string backends;
  for (const auto& b : app.backends().names()) backends += (backends.empty() ? "" : ", ") + b;
  std::cout << "prefpush serve: listening on " << scheme << "://" << host << ":" << port << "/\n"
            << "  database: " << cfg.db_path << "\n"
            << "  backends: " << backends << "\n"
            << (rig_line.empty() ? "" : "  robot:    " + rig_line + "\n") << "  web:      "
            << (cfg.http.web_dir ? *cfg.http.web_dir : std::string("(none found; API only)"))
            << "\n"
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
  if (!std::cout.flush())
    std::cerr << "prefpush serve: cannot write standard output: the lines above are lost"
              << (created && !admin_token_file ? " (the new admin token is in " + token_file + ")"
                                               : std::string())
              << "\n";

  signals.on_signal([&app](int sig) {
    std::cerr << "prefpush serve: signal " << sig << ", stopping\n";
    app.stop();
  });
  server.listen();  // returns after app.stop(), or on a socket error
  signals.close();
  app.stop();
  return 0;
}

}  // namespace
}  // namespace prefpush::cli
