#include "campaign/services.hpp"

namespace prefpush::campaign {

Services::Services(store::Store& store, EventHub& events, const backends::Registry& backends,
                   int worker_threads)
    : ctx{store, events, backends, {}, {}},
      cell_worker_(1, [this](std::int64_t c) { proposer.step(c, Proposer::Part::live_duel); }),
      worker_(worker_threads, [this](std::int64_t c) {
        // A campaign on the cell: its pool duels and recommendation here, its live duel (new
        // pushes) on the cell's thread.
        if (!on_cell(c))
          proposer.step(c);
        else if (proposer.step(c, Proposer::Part::stored_pushes))
          cell_worker_.trigger(c);
      }) {
  ctx.trigger = [this](std::int64_t c) { worker_.trigger(c); };
}

Services::~Services() {
  stop();
}

bool Services::on_cell(std::int64_t campaign) {
  {
    std::lock_guard lk(cell_mutex_);
    if (auto it = on_cell_.find(campaign); it != on_cell_.end()) return it->second;
  }
  const auto row = ctx.store.read([&](store::Repo& r) { return r.campaign(campaign); });
  const backends::BackendEntry* b = row ? ctx.backends.find(row->backend) : nullptr;
  const bool cell = b && b->live_state().has_value();
  std::lock_guard lk(cell_mutex_);
  if (row) on_cell_[campaign] = cell;  // an unknown id may be created later
  return cell;
}

void Services::wait_idle() {
  worker_.wait_idle();  // first: it hands live duels of the cell's campaigns to the cell's worker
  cell_worker_.wait_idle();
}

void Services::stop() {
  worker_.stop();
  cell_worker_.stop();
}

void Services::resume_all() {
  const auto rows = ctx.store.read([](store::Repo& r) { return r.campaigns(); });
  for (const auto& c : rows) worker_.trigger(c.id);
}

}  // namespace prefpush::campaign
