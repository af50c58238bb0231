#pragma once
// The append-only vote log: votes (idempotent by the client's vote_id), undo and restore marks,
// and the agreement between experts on the duels several of them voted.
//
// Rules: only the expert a duel was handed to (duels:next) votes on it; a vote needs both pushes
// reported; a paused or closed campaign takes no votes. A remote expert votes on the duels handed
// to it while the campaign is open to remote voting.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "campaign/context.hpp"
#include "campaign/requests.hpp"

namespace prefpush::campaign {

struct ExpertVotes {
  std::int64_t id = 0;
  std::string name;
  int votes = 0;  // active votes in the campaign
};
struct PairAgreement {
  std::int64_t a_expert_id = 0, b_expert_id = 0;
  int duels = 0;  // duels both voted on
  int agree = 0;  // of those, with the same outcome (a tie is an outcome of its own)
};
struct Agreement {
  std::vector<ExpertVotes> experts;
  std::vector<PairAgreement> pairs;
  int duels = 0, agree = 0;  // over all pairs
};

// A row of the vote log, and whether it is its duel's primary vote (by the expert the live duel
// was given to: the one that feeds the model).
struct ListedVote {
  store::VoteRow vote;
  bool primary = false;
};

class Votes {
 public:
  explicit Votes(Context& ctx) : ctx_(ctx) {}

  // The vote, and whether it was created (false: a retry with the same vote_id).
  std::pair<store::VoteRow, bool> vote(const store::ExpertRow& caller, std::int64_t duel_id,
                                       const VoteRequest& req);
  store::VoteRow undo(const store::ExpertRow& caller, std::int64_t vote_id);
  store::VoteRow restore(const store::ExpertRow& caller, std::int64_t vote_id);
  std::vector<ListedVote> list(const store::ExpertRow& caller, std::int64_t campaign_id);
  Agreement agreement(const store::ExpertRow& caller, std::int64_t campaign_id);

 private:
  store::VoteRow mark(const store::ExpertRow& caller, std::int64_t vote_id, bool undo);
  Context& ctx_;
};

}  // namespace prefpush::campaign
