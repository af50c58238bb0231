// Eigen (through the campaign headers) before httplib.h: see request_parsing.cpp.
#include "http/http_server.hpp"

#include <httplib.h>

#include <sys/socket.h>

#include <chrono>

#include "http/access_log.hpp"
#include "http/guarded_server.hpp"
#include "http/protocol.hpp"
#include "http/routes.hpp"
#include "http/security_headers.hpp"
#include "http/static_files.hpp"

namespace prefpush::http {

HttpServer::HttpServer(HttpConfig config, campaign::Services& services,
                       const backends::Registry& backends)
    : config_(std::move(config)) {
  if (config_.tls_cert.has_value() != config_.tls_key.has_value())
    throw std::invalid_argument("TLS needs both a certificate and a key");
  http_ =
      make_guarded_server(config_.limits, config_.http_threads, config_.tls_cert, config_.tls_key);
  if (!http_)
    throw std::runtime_error("TLS: cannot load certificate '" + *config_.tls_cert + "' / key '" +
                             *config_.tls_key + "'");
  http_->set_payload_max_length(config_.max_body_bytes);
  http_->set_keep_alive_max_count(100000);
  http_->set_tcp_nodelay(true);
  httplib::Headers headers;
  for (const auto& [name, value] : security_headers()) headers.emplace(name, value);
  http_->set_default_headers(std::move(headers));
  if (config_.web_dir) static_files_ = std::make_shared<StaticFiles>(*config_.web_dir);
  if (config_.access_log) {
    access_log_ = std::make_shared<AccessLog>(*config_.access_log);
    http_->set_logger(
        [log = access_log_](const auto& req, const auto& res) { log->write(req, res); });
  }
  http_->set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        send_error(res, 500, "internal", "internal error");
      });
  router_ = std::make_unique<Router>(*http_, services.experts);
  install_routes(*router_, services, backends,
                 ApiInfo{tls(), &streams_, &bo_runs_, &analysis_runs_});
  RouteTable table;
  for (const auto& r : router_->routes()) table.emplace_back(r.method, r.path);
  install_protocol_handlers(*http_, std::move(table));
  if (static_files_)  // after the API routes: httplib tries GET routes in order
    http_->Get("/.*", [files = static_files_](const auto& req, auto& res) {
      if (!files->serve(req, res)) res.status = 404;
    });
}

HttpServer::~HttpServer() {
  stop();
}

int HttpServer::bind() {
  // httplib's default sets SO_REUSEPORT, with which a second prefpush on the same port bound
  // too and the kernel shared the connections between the two servers (and their databases).
  // SO_REUSEADDR alone still allows a restart while old connections are in TIME_WAIT.
  http_->set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  port_ = config_.port == 0 ? http_->bind_to_any_port(config_.host)
                            : (http_->bind_to_port(config_.host, config_.port) ? config_.port : -1);
  if (port_ < 0)
    throw std::runtime_error("cannot listen on " + config_.host + ":" +
                             std::to_string(config_.port));
  raise_listen_backlog(*http_, config_.limits.listen_backlog);
  return port_;
}

void HttpServer::listen() {
  http_->listen_after_bind();
}

void HttpServer::start() {
  if (port_ == 0) bind();
  thread_ = std::thread([this] { listen(); });
  while (!http_->is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

void HttpServer::stop() {
  if (stopped_) return;
  stopped_ = true;
  http_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace prefpush::http
