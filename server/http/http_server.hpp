#pragma once
// The HTTP(S) side of a server: the httplib server with its limits, TLS, the static web folder
// and the REST API routes over the campaign services. Assembled by server/app.cpp.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "backends/registry.hpp"
#include "campaign/services.hpp"
#include "http/limits.hpp"
#include "http/router.hpp"

namespace httplib {
class Server;
}

namespace prefpush::http {

struct HttpConfig {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port
  std::optional<std::string> web_dir;
  std::optional<std::string> tls_cert;  // both set: HTTPS (httplib::SSLServer)
  std::optional<std::string> tls_key;
  int http_threads = 64;  // started at once; the pool grows to limits.max_connections
  std::size_t max_body_bytes = 4u << 20;
  HttpLimits limits;                      // connections, deadlines, event streams, backlog
  std::optional<std::string> access_log;  // "-": stderr, else a file; unset: none
};

class AccessLog;
class StaticFiles;

class HttpServer {
 public:
  HttpServer(HttpConfig config, campaign::Services& services, const backends::Registry& backends);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds the socket (throws std::runtime_error on failure) and returns the port.
  int bind();
  // Serves until stop(); blocking. start() does it on a thread of its own (tests).
  void listen();
  void start();
  void stop();

  bool tls() const { return config_.tls_cert.has_value(); }
  int port() const { return port_; }
  const std::vector<RouteInfo>& routes() const { return router_->routes(); }

 private:
  HttpConfig config_;
  PerExpertCaps streams_{config_.limits.streams_per_expert, config_.limits.max_streams};
  PerExpertCaps bo_runs_{config_.limits.bo_runs_per_expert, config_.limits.max_bo_runs};
  PerExpertCaps analysis_runs_{config_.limits.analysis_runs_per_expert,
                               config_.limits.max_analysis_runs};
  std::shared_ptr<AccessLog> access_log_;
  std::shared_ptr<StaticFiles> static_files_;
  std::unique_ptr<httplib::Server> http_;
  std::unique_ptr<Router> router_;
  std::thread thread_;
  int port_ = 0;
  bool stopped_ = false;
};

}  // namespace prefpush::http
