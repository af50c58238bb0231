#pragma once
// Bearer tokens: random 256-bit secrets shown once; only their SHA-256 (libcrypto) is stored.
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

#include "store/records.hpp"

namespace prefpush::campaign {

// "pp_" + 64 hex digits from the OpenSSL CSPRNG.
std::string new_token();
std::string sha256_hex(const std::string& s);

// Cache of token hash -> expert, so the hot path (votes, duels:next) does not touch SQLite to
// authenticate. Tokens are only created and revoked through the server, which keeps it current.
class TokenCache {
 public:
  std::optional<store::ExpertRow> find(const std::string& sha256) const;
  void put(const std::string& sha256, const store::ExpertRow& e);
  void erase(const std::string& sha256);

 private:
  mutable std::mutex mutex_;
  std::unordered_map<std::string, store::ExpertRow> map_;
};

}  // namespace prefpush::campaign
