#include "http/bearer.hpp"

#include <cctype>

namespace prefpush::http {
namespace {

bool is_space(char c) {
  return c == ' ' || c == '\t';
}

}  // namespace

std::optional<std::string> bearer_token(std::string_view h) {
  while (!h.empty() && is_space(h.front())) h.remove_prefix(1);
  while (!h.empty() && is_space(h.back())) h.remove_suffix(1);
  constexpr std::string_view scheme = "bearer";
  if (h.size() <= scheme.size() || !is_space(h[scheme.size()])) return std::nullopt;
  for (std::size_t i = 0; i < scheme.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(h[i])) != scheme[i]) return std::nullopt;
  h.remove_prefix(scheme.size());
  while (!h.empty() && is_space(h.front())) h.remove_prefix(1);
  // A token is one word (token68): a space inside means this is not one.
  for (char c : h)
    if (is_space(c)) return std::nullopt;
  if (h.empty()) return std::nullopt;
  return std::string(h);
}

}  // namespace prefpush::http
