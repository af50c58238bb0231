#include "campaign/tokens.hpp"

#include <openssl/evp.h>
#include <openssl/rand.h>

#include <stdexcept>

namespace prefpush::campaign {
namespace {
std::string hex(const unsigned char* p, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string s(2 * n, '0');
  for (std::size_t i = 0; i < n; ++i) {
    s[2 * i] = digits[p[i] >> 4];
    s[2 * i + 1] = digits[p[i] & 15];
  }
  return s;
}
}  // namespace

std::string new_token() {
  unsigned char buf[32];
  if (RAND_bytes(buf, sizeof buf) != 1) throw std::runtime_error("token: RAND_bytes failed");
  return "pp_" + hex(buf, sizeof buf);
}

std::string sha256_hex(const std::string& s) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(s.data(), s.size(), md, &len, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("sha256: EVP_Digest failed");
  return hex(md, len);
}

std::optional<store::ExpertRow> TokenCache::find(const std::string& sha256) const {
  std::lock_guard lk(mutex_);
  auto it = map_.find(sha256);
  if (it == map_.end()) return std::nullopt;
  return it->second;
}

void TokenCache::put(const std::string& sha256, const store::ExpertRow& e) {
  std::lock_guard lk(mutex_);
  map_[sha256] = e;
}

void TokenCache::erase(const std::string& sha256) {
  std::lock_guard lk(mutex_);
  map_.erase(sha256);
}

}  // namespace prefpush::campaign
