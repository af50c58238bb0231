#pragma once
// What one client may hold on the HTTP server (issue 9, item 11): how many connections there are
// at once, how long a request may take to arrive, how large its head may be, and how many event
// streams one expert may keep open.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>

namespace prefpush::http {

struct HttpLimits {
  int max_connections = 512;  // open sockets at once; beyond it 503 at once
  // Open sockets from one address (503 beyond): one client holding every slot with slow bodies
  // locked everyone out. Behind a reverse proxy every client has the proxy's address.
  int max_connections_per_peer = 256;
  int head_deadline_s = 10;                // request line and headers must arrive within this
  int request_deadline_s = 60;             // ... and the whole request, body included
  std::size_t max_head_bytes = 32 * 1024;  // 431 beyond it
  int keep_alive_s = 10;                   // an idle keep-alive connection is closed after this
  int streams_per_expert = 4;              // open event streams of one expert (429 beyond)
  int max_streams = 256;                   // open event streams in all
  // analysis:bo runs (a learned cost and BO on it, up to minutes of two cores) going at once, of
  // one expert and in all (429 beyond): ten clients that gave up after 5 s kept both cores busy
  // for 100 s.
  int bo_runs_per_expert = 1;
  int max_bo_runs = 2;
  // Analyses (GET .../analysis: k + 1 fits of the learned cost, seconds for a campaign of a few
  // hundred duels) going at once, of one expert and in all (429 beyond): without a cap, requests
  // nobody waited for held every HTTP worker and both cores.
  int analysis_runs_per_expert = 1;
  int max_analysis_runs = 2;
  int listen_backlog = 1024;  // httplib's own is 5 (compiled into Debian's libcpp-httplib)
};

// Counts what experts hold at once (event streams, analysis runs), per expert and in all; a lease
// gives its place back when released.
class PerExpertCaps {
 public:
  PerExpertCaps(int per_expert, int total) : per_expert_(per_expert), total_(total) {}
  // nullptr when the expert or the server is at its cap.
  std::shared_ptr<void> try_acquire(std::int64_t expert_id);
  int open() const;

 private:
  void release(std::int64_t expert_id);

  const int per_expert_, total_;
  mutable std::mutex mutex_;
  std::map<std::int64_t, int> by_expert_;
  int open_ = 0;
};

}  // namespace prefpush::http
