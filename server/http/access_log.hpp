#pragma once
// The access log (issue 9, item 15): one line per request, through spdlog, to stderr or a file:
//   2026-12-15T16:20:01.123Z POST /api/v1/duels/{id}/vote 400 0.8ms expert=3 invalid_argument
//   "outcome: ..."
// method, route template (the path for static files), status, milliseconds since the request
// began to arrive, the caller's expert id, and for every 4xx/5xx the error code and message of
// the answer. Never a header, a query string or a token.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace httplib {
struct Request;
struct Response;
}  // namespace httplib
namespace spdlog {
class logger;
}

namespace prefpush::http {

// What the routing learned about the request served on this thread.
struct RequestTrace {
  std::string route;                      // the template, "" when no API route matched
  std::optional<std::int64_t> expert_id;  // set once the token is known
};
RequestTrace& request_trace();

class AccessLog {
 public:
  // target "-": stderr; otherwise a file, appended to and flushed at every line.
  explicit AccessLog(const std::string& target);
  ~AccessLog();
  void write(const httplib::Request& req, const httplib::Response& res);

 private:
  std::shared_ptr<spdlog::logger> log_;
};

}  // namespace prefpush::http
