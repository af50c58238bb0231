#pragma once
// The token of an "Authorization: Bearer <token>" header (RFC 6750, RFC 9110 11.1): the scheme
// is case-insensitive, spaces or tabs may surround it; anything else is no bearer token.
#include <optional>
#include <string>
#include <string_view>

namespace prefpush::http {

std::optional<std::string> bearer_token(std::string_view authorization);

}  // namespace prefpush::http
