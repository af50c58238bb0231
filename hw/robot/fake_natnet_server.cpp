#include "robot/fake_natnet_server.hpp"

#include <stdexcept>

namespace prefpush::hw::robot {

using natnet::MessageId;

FakeNatNetServer::FakeNatNetServer(FakeNatNetConfig config)
    : config_(std::move(config)),
      command_(Endpoint{"127.0.0.1", 0}),
      current_version_(config_.version),
      buffer_(70000),
      start_(std::chrono::steady_clock::now()) {
  natnet::check_supported(config_.version);
  if (config_.multicast) {
    if (config_.multicast_port == 0)
      throw std::invalid_argument("fake NatNet: multicast_port is 0");
    multicast_out_.emplace(Endpoint{"127.0.0.1", 0});
    multicast_out_->set_multicast_interface("127.0.0.1");
  }
  thread_ = std::thread([this] { run(); });
}

FakeNatNetServer::~FakeNatNetServer() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

void FakeNatNetServer::set_pose(const BodyPose& pose) {
  std::lock_guard lock(mutex_);
  pose_ = pose;
}

void FakeNatNetServer::set_faults(const NatNetFaults& faults) {
  std::lock_guard lock(mutex_);
  if (faults.freeze_pose && !faults_.freeze_pose) frozen_pose_ = pose_;
  faults_ = faults;
}

void FakeNatNetServer::set_next_frame_number(std::int32_t frame) {
  std::lock_guard lock(mutex_);
  frame_number_ = frame - 1;  // stream_frame counts first
}

void FakeNatNetServer::restart() {
  std::lock_guard lock(mutex_);
  frame_number_ = -1;
  current_version_ = config_.version;  // a Bitstream request is forgotten too
  if (!config_.multicast) client_.reset();
}

NatNetFaults FakeNatNetServer::faults() const {
  std::lock_guard lock(mutex_);
  return faults_;
}

bool FakeNatNetServer::has_client() const {
  std::lock_guard lock(mutex_);
  return client_.has_value();
}

void FakeNatNetServer::run() {
  const auto period = std::chrono::duration<double>(1.0 / config_.rate_hz);
  auto next = std::chrono::steady_clock::now();
  while (running_) {
    serve_commands();
    const auto now = std::chrono::steady_clock::now();
    if (now >= next) {
      stream_frame();
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      if (next < now) next = now;  // do not burst after a stall
    }
  }
}

void FakeNatNetServer::serve_commands() {
  const auto got = command_.receive(buffer_, std::chrono::milliseconds(1));
  if (!got) return;
  natnet::Packet p;
  try {
    p = natnet::decode_packet(std::span(buffer_.data(), got->size));
  } catch (const DecodeError&) {
    return;
  }
  switch (static_cast<MessageId>(p.id)) {
    case MessageId::connect: {
      natnet::ServerInfo info;
      info.natnet = config_.version;
      info.clock_hz = config_.clock_hz;
      info.multicast = config_.multicast;
      info.data_port = config_.multicast ? config_.multicast_port : 0;
      {
        std::lock_guard lock(mutex_);
        client_ = got->from;
        current_version_ = config_.version;
      }
      command_.send_to(got->from, natnet::encode_server_info(info));
      break;
    }
    case MessageId::request_model_def: {
      natnet::ModelDef def;
      def.marker_set_names = {config_.body_name, "all"};
      natnet::RigidBodyDescription d;
      d.name = config_.body_name;
      d.id = config_.body_id;
      d.marker_offsets = {{0.03f, 0, 0}, {0, 0.03f, 0}, {-0.03f, -0.03f, 0}};
      def.rigid_bodies = {d};
      std::lock_guard lock(mutex_);
      command_.send_to(got->from, natnet::encode_model_def(def, current_version_, 1));
      break;
    }
    case MessageId::request: {
      ByteReader r(p.payload);
      std::string text;
      try {
        text = r.read_cstring("request");
      } catch (const DecodeError&) {
        return;
      }
      if (text.rfind("Bitstream,", 0) == 0) {
        const auto dot = text.find('.', 10);
        natnet::Version v;
        v.major = static_cast<std::uint8_t>(std::stoi(text.substr(10)));
        v.minor = dot == std::string::npos
                      ? 0
                      : static_cast<std::uint8_t>(std::stoi(text.substr(dot + 1)));
        std::lock_guard lock(mutex_);
        current_version_ = v;
      }
      command_.send_to(got->from, natnet::encode_response(text));
      break;
    }
    case MessageId::keep_alive:
      ++keepalives_;
      break;
    default:
      break;
  }
}

void FakeNatNetServer::stream_frame() {
  std::lock_guard lock(mutex_);
  const auto f = faults_;
  if (!f.frozen_frame_number) ++frame_number_;  // a dropped frame still consumes its number
  if (f.silent) return;
  if (f.drop_probability > 0 && std::uniform_real_distribution<>(0, 1)(rng_) < f.drop_probability)
    return;
  const Endpoint to = config_.multicast ? Endpoint{config_.multicast_group, config_.multicast_port}
                                        : client_.value_or(Endpoint{});
  if (to.port == 0) return;
  UdpSocket& out = multicast_out_ ? *multicast_out_ : command_;
  if (f.garbage) {
    std::vector<std::uint8_t> junk(40 + rng_() % 100);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng_());
    junk[0] = 7, junk[1] = 0;  // looks like a frame id
    out.send_to(to, junk);
    return;
  }
  const BodyPose& pose = f.pose_override ? *f.pose_override : f.freeze_pose ? frozen_pose_ : pose_;
  natnet::Frame frame;
  frame.frame_number = frame_number_;
  if (!f.omit_body) {
    natnet::RigidBody b;
    b.id = config_.body_id;
    b.x = static_cast<float>(pose.x), b.y = static_cast<float>(pose.y),
    b.z = static_cast<float>(pose.z);
    b.qx = static_cast<float>(pose.qx), b.qy = static_cast<float>(pose.qy);
    b.qz = static_cast<float>(pose.qz), b.qw = static_cast<float>(pose.qw);
    b.mean_error = 0.0002f;
    b.params = (pose.tracked && !f.untracked) ? 1 : 0;
    frame.rigid_bodies.push_back(b);
  }
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  frame.software_timestamp = t;
  frame.mid_exposure_ticks = static_cast<std::uint64_t>(t * static_cast<double>(config_.clock_hz));
  frame.transmit_ticks = frame.data_received_ticks = frame.mid_exposure_ticks;
  frame.has_precision_timestamp = current_version_.has_section_sizes();
  out.send_to(to, natnet::encode_frame(frame, current_version_));
  ++frames_sent_;
}

}  // namespace prefpush::hw::robot
