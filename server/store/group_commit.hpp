#pragma once
// Group commit: write jobs that arrive together share one transaction and one fsync. With
// synchronous=FULL every commit waits for the disk; fifty experts voting at once would otherwise
// queue behind fifty fsyncs. A job is acknowledged only after the commit that holds it, so an
// acknowledged vote is still durable.
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include "store/db.hpp"

namespace prefpush::store {

class GroupCommit {
 public:
  // `store_mutex` guards `db`; the committer holds it for the length of a batch.
  GroupCommit(Db& db, std::mutex& store_mutex);
  ~GroupCommit();
  GroupCommit(const GroupCommit&) = delete;
  GroupCommit& operator=(const GroupCommit&) = delete;

  // Runs `job` in the shared transaction, with the store mutex held, inside its own savepoint:
  // a job that throws is rolled back alone and its exception is rethrown here. Returns when the
  // batch holding the job has been committed.
  void run(const std::function<void()>& job);

 private:
  struct Item {
    const std::function<void()>* job;
    std::exception_ptr error;
    bool done = false;
  };
  void loop();

  Db& db_;
  std::mutex& store_mutex_;
  std::mutex mutex_;
  std::condition_variable queued_, finished_;
  std::deque<Item*> queue_;
  bool stop_ = false;
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace prefpush::store
