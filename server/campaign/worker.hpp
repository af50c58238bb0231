#pragma once
// Background model work: a few threads run a job per campaign. Work within a campaign is
// serialised (a campaign is never run by two threads at once; a trigger while it runs makes it
// run once more afterwards), different campaigns proceed in parallel.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

namespace prefpush::campaign {

class Worker {
 public:
  using Job = std::function<void(std::int64_t campaign)>;
  Worker(int threads, Job job);
  ~Worker();  // stop()
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  void trigger(std::int64_t campaign);
  // Waits until no job is queued or running (tests, orderly shutdown).
  void wait_idle();

  // Finishes the running jobs, drops queued ones, joins the threads.
  void stop();

 private:
  void loop();
  struct Slot {
    bool queued = false;
    bool running = false;
    bool again = false;
  };
  Job job_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::condition_variable idle_cv_;
  std::deque<std::int64_t> queue_;
  std::map<std::int64_t, Slot> slots_;
  int running_ = 0;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace prefpush::campaign
