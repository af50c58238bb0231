#include "campaign/worker.hpp"

namespace prefpush::campaign {

Worker::Worker(int threads, Job job) : job_(std::move(job)) {
  for (int i = 0; i < (threads < 1 ? 1 : threads); ++i) threads_.emplace_back([this] { loop(); });
}

Worker::~Worker() {
  stop();
}

void Worker::trigger(std::int64_t campaign) {
  {
    std::lock_guard lk(mutex_);
    if (stopping_) return;
    Slot& s = slots_[campaign];
    if (s.running) {
      s.again = true;
      return;
    }
    if (s.queued) return;
    s.queued = true;
    queue_.push_back(campaign);
  }
  cv_.notify_one();
}

void Worker::wait_idle() {
  std::unique_lock lk(mutex_);
  idle_cv_.wait(lk, [&] { return stopping_ || (queue_.empty() && running_ == 0); });
}

void Worker::stop() {
  {
    std::lock_guard lk(mutex_);
    if (stopping_ && threads_.empty()) return;
    stopping_ = true;
    queue_.clear();
  }
  cv_.notify_all();
  idle_cv_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

void Worker::loop() {
  std::unique_lock lk(mutex_);
  while (true) {
    cv_.wait(lk, [&] { return stopping_ || !queue_.empty(); });
    if (stopping_) return;
    const std::int64_t c = queue_.front();
    queue_.pop_front();
    Slot& s = slots_[c];
    s.queued = false;
    s.running = true;
    ++running_;
    lk.unlock();
    job_(c);  // the job catches its own exceptions
    lk.lock();
    --running_;
    Slot& after = slots_[c];
    after.running = false;
    if (after.again && !stopping_) {
      after.again = false;
      after.queued = true;
      queue_.push_back(c);
      cv_.notify_one();
    }
    if (queue_.empty() && running_ == 0) idle_cv_.notify_all();
  }
}

}  // namespace prefpush::campaign
