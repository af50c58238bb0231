#pragma once
// Experiments (pushes). For backend none an external runner drives each one through a state
// machine: pending -> claimed by X (status running) -> reported (immutable), or back to pending
// when X reports the run failed (logged). A report on a pending experiment claims it in the same
// step; one on another runner's claim is refused.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "campaign/context.hpp"
#include "campaign/read_model.hpp"
#include "campaign/requests.hpp"

namespace prefpush::campaign {

struct ExperimentDetail {
  store::ExperimentRow row;
  engine::Space space;
  std::optional<std::string> trajectory;  // stored JSON text, when asked for
};

class Experiments {
 public:
  explicit Experiments(Context& ctx) : ctx_(ctx) {}

  ExperimentDetail get(const store::ExpertRow& caller, std::int64_t id, bool trajectory);
  std::vector<ExperimentDetail> list(const store::ExpertRow& caller, std::int64_t campaign_id);
  ExperimentDetail claim(const store::ExpertRow& caller, std::int64_t id);
  ExperimentDetail report(const store::ExpertRow& caller, std::int64_t id,
                          const ExperimentReport& report);
  // The claimant (or an admin, releasing a stuck claim) says the push failed: the failure is
  // logged with its reason and the experiment is pending again, for a runner to run anew.
  ExperimentDetail fail(const store::ExpertRow& caller, std::int64_t id,
                        const ExperimentFailure& failure);

 private:
  Context& ctx_;
};

}  // namespace prefpush::campaign
