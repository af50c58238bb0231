#include "campaign/experts.hpp"

#include <algorithm>
#include <stdexcept>

#include "campaign/errors.hpp"

namespace prefpush::campaign {

std::optional<store::ExpertRow> Experts::authenticate(const std::string& token) {
  if (token.empty() || token.size() > 256) return std::nullopt;
  const std::string h = sha256_hex(token);
  if (auto e = cache_.find(h)) return e;
  // Filled under the store lock, as revoke() empties it: a revocation is never undone by a
  // lookup that read the row just before it.
  return ctx_.store.read([&](store::Repo& r) {
    auto e = r.expert_by_token_sha256(h);
    if (e) cache_.put(h, *e);
    return e;
  });
}

NewToken Experts::insert_token(store::Repo& r, const store::ExpertRow& e) {
  NewToken t{e, 0, new_token()};
  t.token_id = r.insert_token(e.id, sha256_hex(t.token));
  return t;
}

std::optional<NewToken> Experts::ensure_admin(const std::optional<std::string>& token_from_file) {
  return ctx_.store.write([&](store::Repo& r) -> std::optional<NewToken> {
    if (token_from_file) {
      const std::string h = sha256_hex(*token_from_file);
      if (auto e = r.expert_by_token_sha256(h)) {
        if (e->role != "admin")
          throw std::invalid_argument(
              "--admin-token-file: the token belongs to a non-admin expert");
        return std::nullopt;
      }
      // A revoked token stays revoked (the file may be the leaked copy); before, the start failed
      // on the database's unique key with an SQL message.
      if (r.token_by_sha256(h))
        throw std::invalid_argument(
            "--admin-token-file: the token in this file was revoked; remove the file to have a "
            "new admin token written to it, or put a valid admin token in it");
      std::int64_t admin_id = 0;
      for (const auto& e : r.experts())
        if (e.role == "admin") {
          admin_id = e.id;
          break;
        }
      if (admin_id == 0) admin_id = r.insert_expert("admin", "admin", "human");
      r.insert_token(admin_id, h);
      return std::nullopt;
    }
    if (r.count_role("admin") > 0) return std::nullopt;
    const std::int64_t id = r.insert_expert("admin", "admin", "human");
    return insert_token(r, *r.expert(id));
  });
}

NewToken Experts::create(const ExpertSpec& spec) {
  spec.check();
  return ctx_.store.write([&](store::Repo& r) {
    if (r.expert_by_name(spec.name)) throw conflict("an expert named '" + spec.name + "' exists");
    const std::int64_t id = r.insert_expert(spec.name, spec.role, spec.kind);
    return insert_token(r, *r.expert(id));
  });
}

NewToken Experts::issue_token(std::int64_t expert_id) {
  return ctx_.store.write([&](store::Repo& r) {
    auto e = r.expert(expert_id);
    if (!e) throw not_found("expert " + std::to_string(expert_id) + " does not exist");
    return insert_token(r, *e);
  });
}

std::vector<store::ExpertRow> Experts::list() {
  return ctx_.store.read([](store::Repo& r) { return r.experts(); });
}

std::vector<store::TokenRow> Experts::tokens(const store::ExpertRow& caller,
                                             std::int64_t expert_id) {
  if (caller.role != "admin" && caller.id != expert_id)
    throw forbidden("only an admin sees the tokens of another expert");
  return ctx_.store.read([&](store::Repo& r) {
    if (!r.expert(expert_id))
      throw not_found("expert " + std::to_string(expert_id) + " does not exist");
    return r.tokens_of(expert_id);
  });
}

store::TokenRow Experts::revoke(const store::ExpertRow& caller, std::int64_t token_id) {
  std::vector<std::int64_t> released;
  store::TokenRow t = ctx_.store.write([&](store::Repo& r) {
    auto t = r.token(token_id);
    if (!t) throw not_found("token " + std::to_string(token_id) + " does not exist");
    if (caller.role != "admin" && t->expert_id != caller.id)
      throw forbidden("token " + std::to_string(token_id) + " belongs to another expert");
    // The last admin token would leave nobody to manage experts until a restart with a new token
    // file (a probe revoked it, and the server then refused its own token file at start).
    const auto owner = r.expert(t->expert_id);
    if (!t->revoked_at && owner && owner->role == "admin" && r.count_live_admin_tokens() == 1)
      throw conflict("token " + std::to_string(token_id) +
                     " is the last admin token; issue another admin token first");
    r.revoke_token(token_id);
    cache_.erase(t->sha256);
    // An expert left without a token can never vote on the live duels they hold: those go back
    // to their campaigns (a UI probe found a campaign held at 19 of 20 votes for good).
    const auto tokens = r.tokens_of(t->expert_id);
    if (std::none_of(tokens.begin(), tokens.end(), [](const auto& k) { return !k.revoked_at; }))
      released = r.release_open_method_duels(t->expert_id);
    return *r.token(token_id);
  });
  for (const std::int64_t c : released) ctx_.trigger(c);
  return t;
}

}  // namespace prefpush::campaign
