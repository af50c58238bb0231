// Load program for the HTTP-layer bounds (issue 9, items 11 and 14), bounded and loopback only:
//   1. burst: N clients connect at once and each asks /api/v1/health once (connect+answer time;
//      a listen backlog of 5 shows as ~1 s SYN retries);
//   2. hold: S sockets send one header line a second and E event streams from one token stay
//      open, while /api/v1/health is asked R times (latency of each, failures).
//
//   build/release/tests/bench/bench_http_limits [--clients 50] [--slow 70] [--streams 70]
//                                                [--backlog 1024] [--rounds 10]
#include "app.hpp"  // before httplib.h (glibc's _res macro vs Eigen)

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

using namespace prefpush;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

double pct(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

void report(const char* name, const std::vector<double>& ms, int failed) {
  std::printf("%-40s n=%4zu  p50=%8.1f ms  p99=%8.1f ms  max=%8.1f ms  failed=%d\n", name,
              ms.size(), pct(ms, 0.5), pct(ms, 0.99),
              ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end()), failed);
}

int open_socket(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  timeval tv{20, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

int arg(int argc, char** argv, const std::string& name, int def) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return std::stoi(argv[i + 1]);
  return def;
}

}  // namespace

int main(int argc, char** argv) {
  const int clients = arg(argc, argv, "--clients", 50), slow = arg(argc, argv, "--slow", 70);
  const int streams = arg(argc, argv, "--streams", 70), rounds = arg(argc, argv, "--rounds", 10);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("prefpush-bench-limits-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  AppConfig cfg;
  cfg.db_path = (dir / "bench.db").string();
  cfg.http.port = 0;
  cfg.http.limits.listen_backlog = arg(argc, argv, "--backlog", cfg.http.limits.listen_backlog);
  auto server = std::make_unique<App>(cfg, backends::Registry{});
  const std::string admin = server->services().experts.ensure_admin(std::nullopt)->token;
  server->http().bind();
  server->http().start();
  const int port = server->http().port();
  std::printf("listen backlog %d, %d http threads ready, at most %d connections\n",
              cfg.http.limits.listen_backlog, cfg.http.http_threads,
              cfg.http.limits.max_connections);

  {  // 1. burst
    std::vector<double> ms(static_cast<std::size_t>(clients), -1);
    std::vector<std::thread> th;
    const auto start = Clock::now() + std::chrono::milliseconds(100);
    for (int i = 0; i < clients; ++i)
      th.emplace_back([&, i] {
        std::this_thread::sleep_until(start);
        httplib::Client c("127.0.0.1", port);
        c.set_connection_timeout(10, 0);
        c.set_read_timeout(10, 0);
        const auto t = Clock::now();
        auto r = c.Get("/api/v1/health");
        if (r && r->status == 200) ms[static_cast<std::size_t>(i)] = ms_since(t);
      });
    for (auto& t : th) t.join();
    std::vector<double> ok;
    for (double m : ms)
      if (m >= 0) ok.push_back(m);
    report(("burst: " + std::to_string(clients) + " clients connect at once").c_str(), ok,
           clients - static_cast<int>(ok.size()));
  }

  {  // 2. hold
    httplib::Client admin_client("127.0.0.1", port);
    const nlohmann::json body = {
        {"name", "bench"},
        {"backend", "none"},
        {"space", nlohmann::json::array({{{"name", "x"}, {"low", 0.0}, {"high", 1.0}}})},
        {"init_duels", 1},
        {"budget", 3}};
    auto created = admin_client.Post("/api/v1/campaigns", {{"Authorization", "Bearer " + admin}},
                                     body.dump(), "application/json");
    const auto campaign = nlohmann::json::parse(created->body)["id"].get<std::int64_t>();
    std::vector<int> fds;
    for (int i = 0; i < slow; ++i) {
      const int fd = open_socket(port);
      if (fd >= 0) ::send(fd, "GET /api/v1/health HTTP/1.1\r\n", 29, MSG_NOSIGNAL);
      fds.push_back(fd);
    }
    int streams_open = 0, streams_refused = 0;
    std::vector<int> sse;
    const std::string req = "GET /api/v1/campaigns/" + std::to_string(campaign) +
                            "/events HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + admin +
                            "\r\n\r\n";
    for (int i = 0; i < streams; ++i) {
      const int fd = open_socket(port);
      if (fd < 0) continue;
      ::send(fd, req.data(), req.size(), MSG_NOSIGNAL);
      sse.push_back(fd);
    }
    for (int fd : sse) {
      char head[13] = {0};
      if (::recv(fd, head, 12, MSG_WAITALL) == 12) {
        if (std::string(head + 9, 3) == "200") ++streams_open;
        if (std::string(head + 9, 3) == "429") ++streams_refused;
      }
    }
    std::printf("%d slow sockets, %d event streams open, %d refused (429)\n", slow, streams_open,
                streams_refused);
    std::vector<double> ms;
    int failed = 0;
    for (int r = 0; r < rounds; ++r) {
      for (std::size_t i = 0; i < fds.size(); ++i) {
        const std::string line = "X-Slow-" + std::to_string(r) + ": 1\r\n";
        if (fds[i] >= 0) ::send(fds[i], line.data(), line.size(), MSG_NOSIGNAL);
      }
      httplib::Client c("127.0.0.1", port);
      c.set_connection_timeout(10, 0);
      c.set_read_timeout(10, 0);
      const auto t = Clock::now();
      auto res = c.Get("/api/v1/health");
      if (res && res->status == 200)
        ms.push_back(ms_since(t));
      else
        ++failed;
      std::this_thread::sleep_for(std::chrono::seconds(1));
    }
    report("hold: health while slow sockets + streams", ms, failed);
    for (int fd : fds)
      if (fd >= 0) ::close(fd);
    for (int fd : sse) ::close(fd);
  }
  server.reset();
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return 0;
}
