#pragma once
// Handing out duels. A live duel belongs to the expert duels:next gave it to; remote experts get
// the campaign's recorded duels first, then pairs of stored pushes chosen for them (pool duels).
// The same open duel is returned until it is voted or skipped.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "campaign/context.hpp"
#include "campaign/read_model.hpp"

namespace prefpush::campaign {

struct NextDuel {
  std::string status;  // ready | preparing | waiting | completed | paused | closed
  std::optional<std::int64_t> duel_id;
};

struct DuelDetail {
  store::DuelRow duel;
  engine::Space space;
  store::ExperimentRow a, b;
  std::vector<store::VoteRow> votes;  // active votes
  std::optional<std::int64_t> viewer;
  // The stored trajectory JSON texts, when asked for (spliced into the answer, not re-parsed).
  std::optional<std::string> trajectory_a, trajectory_b;
};

class Duels {
 public:
  explicit Duels(Context& ctx) : ctx_(ctx) {}

  NextDuel next(const store::ExpertRow& caller, std::int64_t campaign_id);
  // next(), waiting up to wait_ms for a duel being prepared.
  NextDuel next_wait(const store::ExpertRow& caller, std::int64_t campaign_id, int wait_ms);
  DuelDetail get(const store::ExpertRow& caller, std::int64_t duel_id, bool trajectories);
  std::vector<DuelDetail> list(const store::ExpertRow& caller, std::int64_t campaign_id);
  // The caller's open duel is set aside without a vote.
  void skip(const store::ExpertRow& caller, std::int64_t duel_id);

 private:
  Context& ctx_;
};

// The detail of one duel row as the caller may see it (store lock held by the caller): a remote
// expert sees only their own vote, as in /votes, the export and the event stream.
DuelDetail duel_detail(store::Repo& r, const store::DuelRow& d, const engine::Space& space,
                       const store::ExpertRow& caller);

}  // namespace prefpush::campaign
