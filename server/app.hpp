#pragma once
// One server process, assembled: the SQLite store, the backend registry, the event hub, the
// campaign services with their worker, and the HTTP server over them. Built by `prefpush serve`
// and by the in-process tests and benchmarks.
#include <memory>
#include <optional>
#include <string>

#include "backends/registry.hpp"
#include "campaign/events.hpp"
#include "campaign/services.hpp"
#include "http/http_server.hpp"
#include "store/store.hpp"

namespace prefpush {

struct AppConfig {
  std::string db_path = "prefpush.db";
  http::HttpConfig http;
  int worker_threads = 2;  // background model work
};

class App {
 public:
  App(AppConfig config, backends::Registry backends);
  ~App();  // stop()
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  // Releases event streams and long polls, stops the HTTP server, then the worker.
  void stop();

  store::Store& store() { return store_; }
  campaign::Services& services() { return services_; }
  http::HttpServer& http() { return http_; }
  const backends::Registry& backends() const { return backends_; }

 private:
  AppConfig config_;
  backends::Registry backends_;
  store::Store store_;
  campaign::EventHub events_;
  campaign::Services services_;
  http::HttpServer http_;
  bool stopped_ = false;
};

}  // namespace prefpush
