#pragma once
// Who may see and do what. Roles, from most to least privileged: admin (everything), expert
// (campaigns, live duels, votes, reports), remote (votes on campaigns opened to remote voting).
#include <initializer_list>
#include <string>

#include "campaign/errors.hpp"
#include "store/records.hpp"

namespace prefpush::campaign {

inline bool is_remote(const store::ExpertRow& e) {
  return e.role == "remote";
}

inline void require_role(const store::ExpertRow& e, std::initializer_list<const char*> roles) {
  for (const char* r : roles)
    if (e.role == r) return;
  throw forbidden("role '" + e.role + "' may not do this");
}

// A remote expert sees a campaign only while it is open to remote voting.
inline void check_visible(const store::ExpertRow& caller, const store::CampaignRow& c) {
  if (is_remote(caller) && !c.remote_open)
    throw forbidden("campaign " + std::to_string(c.id) + " is not open to remote voting");
}

// A remote expert sees only their own votes, in every answer (/duels, /duels/{id}, /history,
// /votes, the export, the event stream): an attack probe found the lab's votes in the first two.
inline bool sees_vote(const store::ExpertRow& caller, const store::VoteRow& v) {
  return !is_remote(caller) || v.expert_id == caller.id;
}

// The campaign's model (its optimiser state, posterior and recommendation) is fitted on the lab's
// votes: a remote expert votes without it, so their votes do not lean on it and they cannot read
// the lab's votes back from it (an attack probe read every lab vote off the export's optimiser
// state, and could rank the pushes by /model).
inline bool sees_model(const store::ExpertRow& caller) {
  return !is_remote(caller);
}

inline void require_model(const store::ExpertRow& caller, std::int64_t campaign_id) {
  if (!sees_model(caller))
    throw forbidden("campaign " + std::to_string(campaign_id) +
                    ": its model is fitted on the lab's votes, and a remote expert votes "
                    "without it");
}

// A duel row as the caller may see it: a remote expert is not told which lab expert it was given
// to (with the votes hidden, assigned_expert_id still named who voted), nor the recommendation
// the model made with it.
inline store::DuelRow as_seen_by(const store::ExpertRow& caller, store::DuelRow d) {
  if (is_remote(caller) && d.assigned_expert_id != caller.id) d.assigned_expert_id.reset();
  if (!sees_model(caller)) d.recommended_json.reset();
  return d;
}

// Pausing, closing or opening a campaign to remote voting, and aborting its robot push, are for
// its creator or an admin.
inline void require_owner(const store::ExpertRow& caller, const store::CampaignRow& row) {
  if (caller.role != "admin" && caller.id != row.created_by)
    throw forbidden("campaign " + std::to_string(row.id) +
                    " belongs to another expert; its creator or an admin may change it");
}

}  // namespace prefpush::campaign
