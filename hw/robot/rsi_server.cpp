#include "robot/rsi_server.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace prefpush::hw::robot {
namespace {
constexpr std::uint64_t kMaxIpocStep = 1'000'000;
}  // namespace

RsiServer::RsiServer(RsiServerConfig config) : config_(std::move(config)), socket_(config_.listen) {
  // Fails early on bad limits rather than on the first packet.
  const Box2& box = config_.limits.workspace_mm;
  CorrectionShaper probe(config_.limits, config_.limits.to_base({(box.x_min + box.x_max) / 2,
                                                                 (box.y_min + box.y_max) / 2}));
  thread_ = std::thread([this] { run(); });
}

RsiServer::~RsiServer() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void RsiServer::set_target(Vec2 v) {
  std::lock_guard lock(mutex_);
  if (stop_) return;
  target_ = v;
  target_time_ = std::chrono::steady_clock::now();
}

void RsiServer::hold() {
  std::lock_guard lock(mutex_);
  target_ = {0, 0};
  target_time_ = std::chrono::steady_clock::now();
}

void RsiServer::request_stop() {
  std::lock_guard lock(mutex_);
  target_ = {0, 0};
  stop_ = true;
  armed_ = false;  // a stopped session is spent: the next push needs a session begun after it
}

double RsiServer::silent_s_locked(std::chrono::steady_clock::time_point now) const {
  return std::chrono::duration<double>(now - last_datagram_).count();
}

bool RsiServer::rearm() {
  std::lock_guard lock(mutex_);
  if (armed_) return true;  // a session begun since the last stop (failing here would end it)
  if (silent_s_locked(std::chrono::steady_clock::now()) < config_.session_end_s) {
    stop_ = true;  // a session may still be going: a known one holds with Stop=1
    target_ = {0, 0};
    return false;
  }
  new_session_locked();
  return true;
}

void RsiServer::new_session_locked() {
  known_ = true;
  shaper_.reset();
  peer_.reset();
  arrivals_.clear();
  stop_ = false;     // the last session's Stop=1 is not the new one's
  target_ = {0, 0};  // nor its target: a push drives a session it saw start, after its checks
  target_time_ = {};
  armed_ = true;
  RsiStatus fresh;
  fresh.packets = status_.packets;
  fresh.parse_errors = status_.parse_errors;
  fresh.foreign_packets = status_.foreign_packets;
  fresh.stale_packets = status_.stale_packets;
  fresh.unanswered_packets = status_.unanswered_packets;
  fresh.last_datagram = status_.last_datagram;
  status_ = fresh;
}

bool RsiServer::armed() const {
  std::lock_guard lock(mutex_);
  return armed_;
}

RsiStatus RsiServer::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

void RsiServer::run() {
  std::array<std::uint8_t, 2048> buf{};
  while (running_) {
    bool truncated = false;
    const auto got = socket_.receive(buf, std::chrono::milliseconds(20), &truncated);
    if (!got) continue;
    const auto t0 = std::chrono::steady_clock::now();
    {
      std::lock_guard lock(mutex_);
      // Another sender than the session's robot (while it may still be in its session): never
      // answered, never a tick of the shaper, and it does not count as the robot being there.
      const bool other_address =
          !config_.robot_address.empty() && got->from.address != config_.robot_address;
      if (other_address ||
          (peer_ && !(got->from == *peer_) && silent_s_locked(t0) < config_.session_end_s)) {
        ++status_.foreign_packets;
        continue;
      }
    }
    rsi::RobMessage m;
    rsi::SenMessage reply;
    bool parsed = true;
    try {
      if (truncated) throw rsi::RsiError("datagram larger than " + std::to_string(buf.size()));
      m = rsi::parse_rob(std::string_view(reinterpret_cast<const char*>(buf.data()), got->size));
    } catch (const rsi::RsiError&) {
      parsed = false;
    }
    {
      std::lock_guard lock(mutex_);
      if (!parsed) {
        ++status_.parse_errors;
        // The session's robot is there (a malformed packet is no silence); a stray one is not.
        if (peer_ && got->from == *peer_) last_datagram_ = t0, status_.last_datagram = t0;
        continue;  // no reply: the robot counts it late (Delay), which the safety monitor limits
      }
      reply.type = config_.sen_type;
      reply.ipoc = m.ipoc;
      // Which session is this <Rob> in? After session_end_s of silence the last one is over (a
      // Stop=1 or the controller's Timeout ended it): a new one, whose start this server sees.
      // One within continuity_s of the last goes on the session it is in; but after Stop=1 was
      // sent, within 2.5 periods only (a robot that ignores it streams on; one that left and
      // runs RSI_ON again at once begins a new session, which the held offset would move). One
      // in between may be either, the last session back from a gap or a new one begun soon
      // after it, and no answer is safe for both (offset 0 is the old one's jump back to its
      // RSI_ON pose, the held offset the new one's jump): it is not answered, and the
      // controller's Timeout ends that session where it stands. So is one going when this
      // server starts, which it never saw start.
      const double gap = silent_s_locked(t0);
      const double continuity = status_.stop_sent
                                    ? std::min(config_.continuity_s, 2.5 * config_.limits.period_s)
                                    : config_.continuity_s;
      if (gap >= config_.session_end_s)
        new_session_locked();
      else if (gap >= continuity && known_)
        known_ = false, shaper_.reset(), peer_.reset();
      last_datagram_ = t0;  // refused ones too: a stale datagram is the robot there
      status_.last_datagram = t0;
      if (!known_) {
        ++status_.unanswered_packets;
        continue;
      }
      if (status_.streaming && m.ipoc <= status_.last_ipoc) {
        ++status_.stale_packets;  // a replay or duplicate would tick the shaper once more
        continue;
      }
      // Nor may one datagram move the IPOC far ahead (2^63 from a corrupt packet made every
      // real one after it stale, and the session went unanswered): a million is over 1,000 s
      // in ms, the larger of the two units the manuals suggest.
      if (status_.streaming && m.ipoc - status_.last_ipoc > kMaxIpocStep) {
        ++status_.stale_packets;
        continue;
      }
      if (!peer_) peer_ = got->from;
      arrivals_.push_back(t0);
      if (arrivals_.size() > 25) arrivals_.pop_front();
      if (arrivals_.size() == 25) {
        const double mean =
            std::chrono::duration<double>(arrivals_.back() - arrivals_.front()).count() / 24;
        if (mean < 0.6 * config_.limits.period_s) status_.cycle_too_fast_s = mean;
      }
      if (!shaper_ && m.actual) {
        try {
          shaper_.emplace(config_.limits, Vec2{m.actual->x, m.actual->y});
          status_.start_outside_workspace = false;
        } catch (const std::invalid_argument&) {
          status_.start_outside_workspace = true;  // no motion: zero corrections until rearmed
        }
      }
      const bool fresh =
          std::chrono::duration<double>(t0 - target_time_).count() <= config_.target_valid_s;
      const Vec2 target = (stop_ || !fresh) ? Vec2{} : target_;
      if (shaper_) {
        status_.previous_offset = shaper_->offset();  // what this <Rob>'s RIst reflects
        const Vec2 o = shaper_->tick(target);
        reply.correction.x = o.x;
        reply.correction.y = o.y;
        status_.start = shaper_->start();
        status_.offset = o;
        status_.velocity = shaper_->velocity();
        status_.clamped = shaper_->clamped();
      }
      // Stop only once the shaper is at rest, so ExitMoveCorr never cuts a moving correction.
      reply.stop = stop_ && status_.velocity.norm() == 0;
      status_.stop_sent = status_.stop_sent || reply.stop;
      status_.streaming = true;
      ++status_.packets;
      status_.last_ipoc = m.ipoc;
      if (m.actual) status_.actual = m.actual;
      if (m.delay) status_.robot_delay = *m.delay;
      status_.last_packet = t0;
    }
    socket_.send_to(got->from, rsi::write_sen(reply));
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard lock(mutex_);
    status_.max_reply_us = std::max(status_.max_reply_us, us);
  }
}

}  // namespace prefpush::hw::robot
