#include "app.hpp"

namespace prefpush {

App::App(AppConfig config, backends::Registry backends)
    : config_(std::move(config)),
      backends_(std::move(backends)),
      store_(config_.db_path),
      services_(store_, events_, backends_, config_.worker_threads),
      http_(config_.http, services_, backends_) {
  services_.resume_all();
}

App::~App() {
  stop();
}

void App::stop() {
  if (stopped_) return;
  stopped_ = true;
  events_.shutdown();
  backends_.shutdown();  // a robot push waiting for its reset lets the worker go
  http_.stop();
  services_.stop();
}

}  // namespace prefpush
