#include "robot/natnet_client.hpp"

#include <stdexcept>

namespace prefpush::hw::robot {

using natnet::MessageId;

NatNetClient::NatNetClient(NatNetClientConfig config)
    : config_(std::move(config)), command_(Endpoint{config_.local_address, 0}), buffer_(70000) {}

NatNetClient::~NatNetClient() {
  stop();
}

std::optional<natnet::Packet> NatNetClient::wait_for(MessageId id,
                                                     const std::vector<std::uint8_t>& request,
                                                     const char* step) {
  const auto deadline = std::chrono::steady_clock::now() + config_.handshake_timeout;
  auto next_send = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::chrono::steady_clock::now() >= next_send) {
      command_.send_to(config_.server, request);
      next_send += std::chrono::milliseconds(200);  // a lost request is resent
    }
    const auto got = command_.receive(buffer_, std::chrono::milliseconds(20));
    if (!got) continue;
    try {
      const auto p = natnet::decode_packet(std::span(buffer_.data(), got->size));
      if (p.id == static_cast<std::uint16_t>(id)) return p;
      if (natnet::is_unrecognized(p.id))
        throw std::runtime_error(std::string("NatNet ") + step +
                                 ": server did not recognise the request");
    } catch (const DecodeError&) {
      ++decode_errors_;
    }
  }
  throw std::runtime_error(std::string("NatNet ") + step + ": no answer from " +
                           config_.server.address + ":" + std::to_string(config_.server.port) +
                           " within " + std::to_string(config_.handshake_timeout.count()) + " ms");
}

void NatNetClient::start() {
  if (running_) return;
  const auto info = wait_for(MessageId::server_info, natnet::encode_connect(config_.bitstream),
                             "connect (SERVERINFO)");
  info_ = natnet::decode_server_info(info->payload);
  version_ = info_.natnet;
  // The layout can only be changed in unicast (hw-protocols.md §1.4).
  if (!config_.multicast && config_.bitstream.major != 0 && !(config_.bitstream == version_)) {
    const auto want = config_.bitstream;
    const auto resp = wait_for(MessageId::response,
                               natnet::encode_request("Bitstream," + std::to_string(want.major) +
                                                      "." + std::to_string(want.minor)),
                               "bitstream request");
    const auto text = natnet::decode_response(resp->payload);
    if (text != "0" && text.rfind("Bitstream", 0) != 0)
      throw std::runtime_error("NatNet bitstream request refused: " + text);
    version_ = want;
  }
  natnet::check_supported(version_);
  const auto defs =
      wait_for(MessageId::model_def, natnet::encode_empty(MessageId::request_model_def),
               "model definitions");
  body_id_ =
      natnet::rigid_body_id(natnet::decode_model_def(defs->payload, version_), config_.rigid_body);
  if (config_.multicast) {
    const std::uint16_t port = config_.data_port != 0 ? config_.data_port : info_.data_port;
    data_.emplace(Endpoint{"0.0.0.0", port}, true);
    data_->join_multicast(config_.multicast_group, config_.local_address);
  }
  last_heard_ = std::chrono::steady_clock::now();  // the handshake's answers
  running_ = true;
  thread_ = std::thread([this] { run(); });
}

void NatNetClient::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
  data_.reset();
}

bool NatNetClient::needs_handshake() const {
  return restarted_ ||
         std::chrono::steady_clock::now() - last_heard_.load() >= config_.silence_for_handshake;
}

std::optional<PoseSample> NatNetClient::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

void NatNetClient::run() {
  auto next_keepalive = std::chrono::steady_clock::now();
  const auto keepalive = natnet::encode_empty(MessageId::keep_alive);
  while (running_) {
    if (!config_.multicast && std::chrono::steady_clock::now() >= next_keepalive) {
      command_.send_to(config_.server, keepalive);
      next_keepalive += config_.keepalive_period;
    }
    UdpSocket& sock = data_ ? *data_ : command_;
    if (data_) {  // drain command replies so the buffer does not fill
      while (command_.receive(buffer_, std::chrono::milliseconds(0))) {
      }
    }
    bool truncated = false;
    const auto got = sock.receive(buffer_, std::chrono::milliseconds(20), &truncated);
    if (!got) continue;
    if (truncated) {
      ++decode_errors_;
      continue;
    }
    if (got->from.address != config_.server.address) {
      ++foreign_packets_;  // anyone on the network could otherwise steer the push with a pose
      continue;
    }
    last_heard_ = std::chrono::steady_clock::now();
    handle(std::span(buffer_.data(), got->size));
  }
}

void NatNetClient::handle(std::span<const std::uint8_t> datagram) {
  const auto received = std::chrono::steady_clock::now();
  try {
    const auto p = natnet::decode_packet(datagram);
    if (p.id != static_cast<std::uint16_t>(MessageId::frame_of_data)) return;
    const natnet::Frame f = natnet::decode_frame(p.payload, version_);
    // A repeated or older frame number does not refresh the pose (robot/frame_order.hpp), nor
    // does any frame once Motive has restarted (server_restarted()).
    if (!order_.accept(f.frame_number) || restarted_) return;
    if (order_.restarts() > 0) {
      restarted_ = true;
      return;
    }
    PoseSample s;
    s.frame = f.frame_number;
    s.received = received;
    s.server_time_s = info_.clock_hz > 0 ? static_cast<double>(f.mid_exposure_ticks) /
                                               static_cast<double>(info_.clock_hz)
                                         : f.software_timestamp;
    for (const auto& b : f.rigid_bodies) {
      if (b.id != body_id_) continue;
      s.present = true;
      s.tracked = b.tracked();
      s.x = b.x, s.y = b.y, s.z = b.z;
      s.qx = b.qx, s.qy = b.qy, s.qz = b.qz, s.qw = b.qw;
      s.mean_error = b.mean_error;
    }
    ++frames_;
    {
      std::lock_guard lock(mutex_);
      latest_ = s;
    }
    if (callback_) callback_(s);
  } catch (const DecodeError&) {
    ++decode_errors_;  // one bad datagram is dropped; staleness is the safety monitor's job
  }
}

}  // namespace prefpush::hw::robot
