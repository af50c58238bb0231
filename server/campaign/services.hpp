#pragma once
// The campaign services of one server, wired to one store, event hub and backend registry, with
// the background worker that runs the Proposer. Every write is committed before a call returns.
#include <cstdint>

#include "campaign/analysis.hpp"
#include "campaign/campaigns.hpp"
#include "campaign/cell.hpp"
#include "campaign/context.hpp"
#include "campaign/duels.hpp"
#include "campaign/experiments.hpp"
#include "campaign/experts.hpp"
#include "campaign/insight.hpp"
#include "campaign/proposer.hpp"
#include "campaign/votes.hpp"
#include "campaign/worker.hpp"

namespace prefpush::campaign {

class Services {
 public:
  Services(store::Store& store, EventHub& events, const backends::Registry& backends,
           int worker_threads);
  ~Services();
  Services(const Services&) = delete;
  Services& operator=(const Services&) = delete;

  // Queues a step for every campaign (resume after a restart).
  void resume_all();
  void wait_idle() { worker_.wait_idle(); }
  void stop() { worker_.stop(); }

  Context ctx;
  Experts experts{ctx};
  Campaigns campaigns{ctx};
  Duels duels{ctx};
  Votes votes{ctx};
  Experiments experiments{ctx};
  Insight insight{ctx};
  Cell cell{ctx};
  Proposer proposer{ctx};
  Analyses analyses{ctx.store, ctx.backends};

 private:
  Worker worker_;  // last: its threads use the members above
};

}  // namespace prefpush::campaign
