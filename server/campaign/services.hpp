#pragma once
// The campaign services of one server, wired to one store, event hub and backend registry, with
// the background workers that run the Proposer. Every write is committed before a call returns.
// The live duels of a campaign on a physical cell (backend robot) are made by the cell's own
// thread: their pushes hold it while they wait for the cell or for the operator's reset, and on
// the shared threads two such campaigns held them all and no other campaign got a duel (an attack
// probe). Their pool duels and recommendations, from stored pushes, stay on the shared threads.
#include <cstdint>
#include <map>
#include <mutex>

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
  void wait_idle();
  void stop();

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
  // Does the campaign's backend have a physical cell? (A campaign's backend never changes.)
  bool on_cell(std::int64_t campaign);
  std::mutex cell_mutex_;
  std::map<std::int64_t, bool> on_cell_;
  // Last: their threads use the members above; the shared worker hands live cell duels on.
  Worker cell_worker_;
  Worker worker_;
};

}  // namespace prefpush::campaign
