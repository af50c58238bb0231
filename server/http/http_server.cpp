// Eigen (through the campaign headers) before httplib.h: see request_parsing.cpp.
#include "http/http_server.hpp"

#include <httplib.h>

#include <chrono>

#include "http/routes.hpp"

namespace prefpush::http {

HttpServer::HttpServer(HttpConfig config, campaign::Services& services,
                       const backends::Registry& backends)
    : config_(std::move(config)) {
  if (config_.tls_cert.has_value() != config_.tls_key.has_value())
    throw std::invalid_argument("TLS needs both a certificate and a key");
  if (config_.tls_cert) {
    auto ssl =
        std::make_unique<httplib::SSLServer>(config_.tls_cert->c_str(), config_.tls_key->c_str());
    if (!ssl->is_valid())
      throw std::runtime_error("TLS: cannot load certificate '" + *config_.tls_cert + "' / key '" +
                               *config_.tls_key + "'");
    http_ = std::move(ssl);
  } else {
    http_ = std::make_unique<httplib::Server>();
  }
  const int threads = config_.http_threads;
  http_->new_task_queue = [threads] {
    return new httplib::ThreadPool(static_cast<size_t>(threads));
  };
  http_->set_payload_max_length(config_.max_body_bytes);
  http_->set_keep_alive_max_count(100000);
  http_->set_keep_alive_timeout(10);
  http_->set_tcp_nodelay(true);
  if (config_.web_dir && !http_->set_mount_point("/", *config_.web_dir))
    throw std::runtime_error("--web: '" + *config_.web_dir + "' is not a directory");
  // Every error answer carries the JSON error body, also those httplib makes itself (unknown
  // route, body over the limit).
  http_->set_error_handler(
      httplib::Server::HandlerWithResponse([](const httplib::Request&, httplib::Response& res) {
        if (res.body.empty())
          send_error(res, res.status, code_for_status(res.status),
                     res.status == 413   ? "request body too large"
                     : res.status == 404 ? "no such resource"
                                         : "bad request (HTTP " + std::to_string(res.status) +
                                               "; a POST needs a Content-Length)");
        return httplib::Server::HandlerResponse::Handled;
      }));
  http_->set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        send_error(res, 500, "internal", "internal error");
      });
  router_ = std::make_unique<Router>(*http_, services.experts);
  install_routes(*router_, services, backends, ApiInfo{tls()});
}

HttpServer::~HttpServer() {
  stop();
}

int HttpServer::bind() {
  port_ = config_.port == 0 ? http_->bind_to_any_port(config_.host)
                            : (http_->bind_to_port(config_.host, config_.port) ? config_.port : -1);
  if (port_ < 0)
    throw std::runtime_error("cannot listen on " + config_.host + ":" +
                             std::to_string(config_.port));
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
