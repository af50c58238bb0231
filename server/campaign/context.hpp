#pragma once
// What the campaign resources share: the store, the event hub, the backends, what experts are
// waiting for (the worker's demand) and the worker's trigger. Owned by Services (services.hpp).
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "backends/registry.hpp"
#include "campaign/events.hpp"
#include "store/store.hpp"

namespace prefpush::campaign {

// Who waits for what, per campaign, and the worker's last error. Guarded by its own mutex, never
// held together with a store call.
class Demand {
 public:
  void want_live(std::int64_t campaign, std::int64_t expert);
  void got_live(std::int64_t campaign, std::int64_t expert);
  // The experts who asked for a live duel and were not yet handed one.
  std::set<std::int64_t> live_waiting(std::int64_t campaign);
  void want_pool(std::int64_t campaign, std::int64_t expert);
  void drop_pool(std::int64_t campaign, std::int64_t expert);
  // Remote experts waiting for a pool duel, first come first served.
  std::vector<std::int64_t> pool_waiting(std::int64_t campaign);
  void set_busy(std::int64_t campaign, bool busy);
  bool busy(std::int64_t campaign);
  void set_error(std::int64_t campaign, std::optional<std::string> error);
  std::optional<std::string> error(std::int64_t campaign);

 private:
  std::mutex mutex_;
  std::map<std::int64_t, std::set<std::int64_t>> live_;
  std::map<std::int64_t, std::vector<std::int64_t>> pool_;  // in order of arrival
  std::map<std::int64_t, int> busy_;  // steps running (a cell campaign may run two at once)
  std::map<std::int64_t, std::string> errors_;
};

struct Context {
  store::Store& store;
  EventHub& events;
  const backends::Registry& backends;
  Demand demand;
  std::function<void(std::int64_t campaign)> trigger;  // asks the worker to step the campaign
};

}  // namespace prefpush::campaign
