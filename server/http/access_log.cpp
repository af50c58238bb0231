#include "http/access_log.hpp"

#include <httplib.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "http/guarded_server.hpp"

namespace prefpush::http {
namespace {

thread_local RequestTrace t_trace;

// Printable ASCII only, quotes and backslashes escaped, at most max characters.
std::string printable(const std::string& s, std::size_t max = 300) {
  std::string out;
  for (unsigned char c : s.substr(0, max)) {
    if (c < 0x20 || c > 0x7e || c == '"' || c == '\\') {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (s.size() > max) out += "...";
  return out;
}

}  // namespace

RequestTrace& request_trace() {
  return t_trace;
}

AccessLog::AccessLog(const std::string& target) {
  spdlog::sink_ptr sink;
  if (target == "-")
    sink = std::make_shared<spdlog::sinks::stderr_sink_mt>();
  else
    sink = std::make_shared<spdlog::sinks::basic_file_sink_mt>(target, /*truncate=*/false);
  // Not registered: several servers (tests) may run in one process.
  log_ = std::make_shared<spdlog::logger>("access", std::move(sink));
  log_->set_pattern("%Y-%m-%dT%H:%M:%S.%eZ %v", spdlog::pattern_time_type::utc);
  log_->flush_on(spdlog::level::info);
}

AccessLog::~AccessLog() = default;

void AccessLog::write(const httplib::Request& req, const httplib::Response& res) {
  RequestTrace trace = std::exchange(t_trace, RequestTrace{});
  double ms = 0;
  if (const ConnectionState* c = current_connection())
    ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                   c->request_start)
             .count();
  const std::string method = req.method.empty() ? "-" : printable(req.method, 16);
  const std::string route =
      !trace.route.empty() ? trace.route : (req.path.empty() ? "-" : printable(req.path, 200));
  const std::string expert = trace.expert_id ? std::to_string(*trace.expert_id) : "-";
  if (res.status < 400) {
    log_->info("{} {} {} {:.1f}ms expert={}", method, route, res.status, ms, expert);
    return;
  }
  // The cause is the answer's own error body: the code and message the client was given.
  const auto body = nlohmann::json::parse(res.body, nullptr, false);
  std::string code = "-", message;
  if (body.is_object() && body.contains("error") && body["error"].is_object()) {
    code = body["error"].value("code", "-");
    message = body["error"].value("message", "");
  }
  const auto level = res.status >= 500 ? spdlog::level::err : spdlog::level::warn;
  log_->log(level, "{} {} {} {:.1f}ms expert={} {} \"{}\"", method, route, res.status, ms, expert,
            printable(code, 40), printable(message));
}

}  // namespace prefpush::http
