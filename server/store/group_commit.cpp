#include "store/group_commit.hpp"

#include <vector>

namespace prefpush::store {

GroupCommit::GroupCommit(Db& db, std::mutex& store_mutex)
    : db_(db), store_mutex_(store_mutex), thread_([this] { loop(); }) {}

GroupCommit::~GroupCommit() {
  {
    std::lock_guard lk(mutex_);
    stop_ = true;
  }
  queued_.notify_all();
  thread_.join();
}

void GroupCommit::run(const std::function<void()>& job) {
  Item item{&job, nullptr, false};
  {
    std::unique_lock lk(mutex_);
    queue_.push_back(&item);
    queued_.notify_one();
    finished_.wait(lk, [&] { return item.done; });
  }
  if (item.error) std::rethrow_exception(item.error);
}

void GroupCommit::loop() {
  for (;;) {
    std::vector<Item*> batch;
    {
      std::unique_lock lk(mutex_);
      queued_.wait(lk, [&] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping and nothing left
      batch.assign(queue_.begin(), queue_.end());
      queue_.clear();
    }
    {
      std::lock_guard store_lock(store_mutex_);
      try {
        Transaction tx(db_);
        for (Item* it : batch) {
          db_.prepare("SAVEPOINT job").run();
          try {
            (*it->job)();
            db_.prepare("RELEASE job").run();
          } catch (...) {
            it->error = std::current_exception();
            db_.prepare("ROLLBACK TO job").run();
            db_.prepare("RELEASE job").run();
          }
        }
        tx.commit();
      } catch (...) {
        // The transaction itself failed (disk full, I/O error): nothing of the batch is stored.
        for (Item* it : batch)
          if (!it->error) it->error = std::current_exception();
      }
    }
    {
      std::lock_guard lk(mutex_);
      for (Item* it : batch) it->done = true;
    }
    finished_.notify_all();
  }
}

}  // namespace prefpush::store
