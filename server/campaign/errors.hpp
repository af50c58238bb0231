#pragma once
// Errors of the campaign rules, independent of any transport: the HTTP layer alone maps them to
// status codes (http/error_mapping.cpp).
#include <stdexcept>
#include <string>

namespace prefpush::campaign {

enum class ErrorKind { invalid, not_found, forbidden, conflict };

class DomainError : public std::runtime_error {
 public:
  DomainError(ErrorKind kind, const std::string& message)
      : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }

 private:
  ErrorKind kind_;
};

inline DomainError invalid(const std::string& m) {
  return DomainError(ErrorKind::invalid, m);
}
inline DomainError not_found(const std::string& m) {
  return DomainError(ErrorKind::not_found, m);
}
inline DomainError forbidden(const std::string& m) {
  return DomainError(ErrorKind::forbidden, m);
}
inline DomainError conflict(const std::string& m) {
  return DomainError(ErrorKind::conflict, m);
}

}  // namespace prefpush::campaign
