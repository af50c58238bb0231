#pragma once
// Experts and their bearer tokens: authentication (cached), the first admin, creation, tokens
// issued and revoked. A revoked token fails at once: the cache entry goes with it.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "campaign/context.hpp"
#include "campaign/requests.hpp"
#include "campaign/tokens.hpp"

namespace prefpush::campaign {

struct NewToken {
  store::ExpertRow expert;
  std::int64_t token_id = 0;
  std::string token;  // shown once
};

class Experts {
 public:
  explicit Experts(Context& ctx) : ctx_(ctx) {}

  std::optional<store::ExpertRow> authenticate(const std::string& token);
  // First start: creates the admin and returns its token; with a token from a file, makes sure
  // it is an admin token (registering it if new) and returns nothing.
  std::optional<NewToken> ensure_admin(const std::optional<std::string>& token_from_file);
  NewToken create(const ExpertSpec& spec);
  NewToken issue_token(std::int64_t expert_id);
  std::vector<store::ExpertRow> list();
  // An admin sees anyone's tokens, an expert only their own.
  std::vector<store::TokenRow> tokens(const store::ExpertRow& caller, std::int64_t expert_id);
  store::TokenRow revoke(const store::ExpertRow& caller, std::int64_t token_id);

 private:
  NewToken insert_token(store::Repo& r, const store::ExpertRow& e);
  Context& ctx_;
  TokenCache cache_;
};

}  // namespace prefpush::campaign
