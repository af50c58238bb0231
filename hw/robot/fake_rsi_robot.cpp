#include "robot/fake_rsi_robot.hpp"

#include <algorithm>
#include <array>

namespace prefpush::hw::robot {

FakeRsiRobot::FakeRsiRobot(FakeRsiConfig config,
                           std::function<void(const rsi::Frame6&, double)> on_cycle)
    : config_(std::move(config)),
      on_cycle_(std::move(on_cycle)),
      socket_(Endpoint{"127.0.0.1", 0}) {}

FakeRsiRobot::~FakeRsiRobot() {
  stop();
}

void FakeRsiRobot::start(const rsi::Frame6& start) {
  stop();
  {
    std::lock_guard lock(mutex_);
    start_ = start;
    state_ = {};
    state_.running = true;
    state_.tcp = start;
    // The IPOC is the controller's clock, not the session's: it goes on across sessions (a
    // restart to 1000 made a new session's packets stale, which hid a jump from the tests).
    if (ipoc_ == 0) ipoc_ = 1000;
  }
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void FakeRsiRobot::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  state_.running = false;
}

void FakeRsiRobot::set_faults(const RsiFaults& faults) {
  std::lock_guard lock(mutex_);
  faults_ = faults;
}

FakeRsiState FakeRsiRobot::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

void FakeRsiRobot::run() {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(config_.period_s));
  auto cycle_start = std::chrono::steady_clock::now();
  std::array<std::uint8_t, 2048> buf{};
  while (running_) {
    const auto deadline = cycle_start + period;
    RsiFaults f;
    rsi::RobMessage rob;
    {
      std::lock_guard lock(mutex_);
      f = faults_;
      ipoc_ += static_cast<std::uint64_t>(config_.period_s * 1000 + 0.5);
      rob.ipoc = ipoc_;
      rsi::Frame6 seen = state_.tcp;
      seen.x += f.rist_error_mm;
      rob.actual = seen;
      rob.delay = static_cast<long>(state_.late_total);
    }
    if (f.silent) {  // gone: no <Rob>, no timeout logic either (the controller is not there)
      std::this_thread::sleep_until(deadline);
      cycle_start = deadline;
      continue;
    }
    const bool dropped =
        f.drop_probability > 0 && std::uniform_real_distribution<>(0, 1)(rng_) < f.drop_probability;
    if (!dropped) socket_.send_to(config_.pc, rsi::write_rob(rob));

    // Wait for the answer with this IPOC until the cycle ends.
    bool on_time = false;
    rsi::SenMessage answer;
    while (!dropped) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= deadline) break;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now);
      const auto got = socket_.receive(buf, std::max(left, std::chrono::milliseconds(1)));
      if (std::chrono::steady_clock::now() > deadline) break;  // too late for this cycle
      if (!got) continue;
      try {
        answer =
            rsi::parse_sen(std::string_view(reinterpret_cast<const char*>(buf.data()), got->size));
      } catch (const rsi::RsiError&) {
        continue;  // malformed: as if late
      }
      if (answer.type != config_.sen_type) {
        std::lock_guard lock(mutex_);
        state_.stop_reason = "SENTYPE mismatch";  // KSS29002 ETHERNET1 on a real controller
        state_.running = false;
        running_ = false;
        break;
      }
      if (answer.ipoc == rob.ipoc) {
        on_time = !f.late_replies;
        break;
      }
    }
    if (!running_) break;

    rsi::Frame6 tcp;
    {
      std::lock_guard lock(mutex_);
      ++state_.cycles;
      if (on_time) {
        state_.late_run = 0;
        const double lim = config_.poscorr_limit_mm;
        state_.correction.x = std::clamp(answer.correction.x, -lim, lim);
        state_.correction.y = std::clamp(answer.correction.y, -lim, lim);
        if (answer.stop && !f.ignore_stop) {
          state_.stop_reason = "Stop";
          state_.running = false;
          running_ = false;
        }
      } else {  // HOLDON=1: the last correction is repeated
        ++state_.late_total;
        if (++state_.late_run >= config_.timeout_cycles) {
          state_.stop_reason = "timeout";
          state_.running = false;
          running_ = false;
        }
      }
      state_.tcp = start_;
      state_.tcp.x += state_.correction.x;
      state_.tcp.y += state_.correction.y;
      tcp = state_.tcp;
    }
    if (on_cycle_) on_cycle_(tcp, config_.period_s);
    std::this_thread::sleep_until(deadline);
    cycle_start = deadline;
  }
}

}  // namespace prefpush::hw::robot
