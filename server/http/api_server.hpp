#pragma once
// One server process: the SQLite store, the campaign service with its worker, the event hub and
// the HTTP(S) server with the REST API v1 and the static web folder.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "campaign/events.hpp"
#include "campaign/service.hpp"
#include "http/limits.hpp"
#include "store/store.hpp"

namespace httplib {
class Server;
}

namespace prefpush::http {

struct ServerConfig {
  std::string db_path = "prefpush.db";
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port
  std::optional<std::string> web_dir;
  std::optional<std::string> tls_cert;  // both set: HTTPS (httplib::SSLServer)
  std::optional<std::string> tls_key;
  int http_threads = 64;   // started at once; the pool grows to limits.max_connections
  int worker_threads = 2;  // background model work
  std::size_t max_body_bytes = 4u << 20;
  HttpLimits limits;                      // connections, deadlines, event streams, backlog
  std::optional<std::string> access_log;  // "-": stderr, else a file; unset: none
  campaign::BackendFactory backends;
  std::vector<std::string> backend_names;
};

struct RouteInfo {
  std::string method;  // GET, POST, DELETE
  std::string path;    // OpenAPI template, e.g. /api/v1/duels/{id}/vote
};

class AccessLog;
class StaticFiles;

class ApiServer {
 public:
  explicit ApiServer(ServerConfig config);
  ~ApiServer();
  ApiServer(const ApiServer&) = delete;
  ApiServer& operator=(const ApiServer&) = delete;

  // Binds the socket (throws std::runtime_error on failure) and returns the port.
  int bind();
  // Serves until stop(); blocking. start() does it on a thread of its own (tests).
  void listen();
  void start();
  void stop();

  bool tls() const { return config_.tls_cert.has_value(); }
  int port() const { return port_; }
  campaign::Service& service() { return *service_; }
  const std::vector<RouteInfo>& routes() const { return routes_; }

 private:
  void install_routes();

  ServerConfig config_;
  std::unique_ptr<store::Store> store_;
  campaign::EventHub events_;
  std::unique_ptr<campaign::Service> service_;
  StreamCaps streams_{config_.limits.streams_per_expert, config_.limits.max_streams};
  std::shared_ptr<AccessLog> access_log_;
  std::shared_ptr<StaticFiles> static_files_;
  std::unique_ptr<httplib::Server> http_;
  std::vector<RouteInfo> routes_;
  std::thread thread_;
  int port_ = 0;
  bool stopped_ = false;
};

}  // namespace prefpush::http
