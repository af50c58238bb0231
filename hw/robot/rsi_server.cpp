#include "robot/rsi_server.hpp"

#include <array>
#include <stdexcept>

namespace prefpush::hw::robot {

RsiServer::RsiServer(RsiServerConfig config) : config_(std::move(config)), socket_(config_.listen) {
  // Fails early on bad limits rather than on the first packet.
  CorrectionShaper probe(config_.limits,
                         {config_.limits.workspace_mm.x_min, config_.limits.workspace_mm.y_min});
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
}

void RsiServer::rearm() {
  std::lock_guard lock(mutex_);
  shaper_.reset();
  stop_ = false;
  target_ = {0, 0};
  const auto packets = status_.packets, errors = status_.parse_errors;
  status_ = {};
  status_.packets = packets;
  status_.parse_errors = errors;
}

RsiStatus RsiServer::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

void RsiServer::run() {
  std::array<std::uint8_t, 2048> buf{};
  while (running_) {
    const auto got = socket_.receive(buf, std::chrono::milliseconds(20));
    if (!got) continue;
    const auto t0 = std::chrono::steady_clock::now();
    rsi::RobMessage m;
    try {
      m = rsi::parse_rob(std::string_view(reinterpret_cast<const char*>(buf.data()), got->size));
    } catch (const rsi::RsiError&) {
      std::lock_guard lock(mutex_);
      ++status_.parse_errors;
      continue;  // no reply: the robot counts it late, and the safety monitor sees the errors
    }
    rsi::SenMessage reply;
    reply.type = config_.sen_type;
    reply.ipoc = m.ipoc;
    {
      std::lock_guard lock(mutex_);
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
