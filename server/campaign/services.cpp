#include "campaign/services.hpp"

namespace prefpush::campaign {

Services::Services(store::Store& store, EventHub& events, const backends::Registry& backends,
                   int worker_threads)
    : ctx{store, events, backends, {}, {}},
      worker_(worker_threads, [this](std::int64_t c) { proposer.step(c); }) {
  ctx.trigger = [this](std::int64_t c) { worker_.trigger(c); };
}

Services::~Services() {
  worker_.stop();
}

void Services::resume_all() {
  const auto rows = ctx.store.read([](store::Repo& r) { return r.campaigns(); });
  for (const auto& c : rows) worker_.trigger(c.id);
}

}  // namespace prefpush::campaign
