#include "http/limits.hpp"

namespace prefpush::http {

std::shared_ptr<void> PerExpertCaps::try_acquire(std::int64_t expert_id) {
  {
    std::lock_guard lock(mutex_);
    int& mine = by_expert_[expert_id];
    if (mine >= per_expert_ || open_ >= total_) {
      if (mine == 0) by_expert_.erase(expert_id);
      return nullptr;
    }
    ++mine;
    ++open_;
  }
  // The lease is a token object whose deleter gives the place back; `this` outlives every
  // response (the server is stopped before its caps are destroyed).
  return std::shared_ptr<void>(new char(0), [this, expert_id](void* p) {
    delete static_cast<char*>(p);
    release(expert_id);
  });
}

int PerExpertCaps::open() const {
  std::lock_guard lock(mutex_);
  return open_;
}

void PerExpertCaps::release(std::int64_t expert_id) {
  std::lock_guard lock(mutex_);
  if (--by_expert_[expert_id] <= 0) by_expert_.erase(expert_id);
  --open_;
}

}  // namespace prefpush::http
