#pragma once
// Errors the API answers with: an HTTP status and a stable machine-readable code, serialised as
// {"error": {"code": "...", "message": "..."}}. Thrown by the HTTP layer itself (parsing, auth);
// the campaign service throws campaign::DomainError, which http/router.cpp maps to these.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace prefpush::http {

class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string code, const std::string& message)
      : std::runtime_error(message), status_(status), code_(std::move(code)) {}
  int status() const { return status_; }
  const std::string& code() const { return code_; }

 private:
  int status_;
  std::string code_;
};

// JSON text of an answer. A message may echo bytes of the request (a query value, a JSON parser's
// "last read"), which need not be UTF-8: they are replaced (U+FFFD) rather than thrown on, which
// turned a bad request into a 500.
inline std::string json_text(const nlohmann::json& j) {
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// The body of every error answer.
inline std::string error_body(const std::string& code, const std::string& message) {
  return json_text(nlohmann::json{{"error", {{"code", code}, {"message", message}}}});
}

inline ApiError bad_request(const std::string& m) {
  return ApiError(400, "invalid_argument", m);
}
inline ApiError unauthorized(const std::string& m) {
  return ApiError(401, "unauthenticated", m);
}
inline ApiError forbidden(const std::string& m) {
  return ApiError(403, "permission_denied", m);
}
inline ApiError not_found(const std::string& m) {
  return ApiError(404, "not_found", m);
}
inline ApiError conflict(const std::string& m) {
  return ApiError(409, "conflict", m);
}

}  // namespace prefpush::http
