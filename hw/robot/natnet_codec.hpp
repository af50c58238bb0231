#pragma once
// OptiTrack NatNet wire format (shared/design/hw-protocols.md §1), as pure functions: bytes in,
// structs out, and the encoders the fake server uses. NatNet 3.x and 4.x only (the 38-byte
// rigid-body record). Every decode error is a DecodeError naming the field.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "robot/byte_io.hpp"

namespace prefpush::hw::robot::natnet {

enum class MessageId : std::uint16_t {
  connect = 0,
  server_info = 1,
  request = 2,
  response = 3,
  request_model_def = 4,
  model_def = 5,
  request_frame = 6,
  frame_of_data = 7,
  message_string = 8,
  disconnect = 9,
  keep_alive = 10,
  disconnect_by_timeout = 11,
  echo_request = 12,
  echo_response = 13,
  discovery = 14,
  unrecognized_request = 100,  // NatNetTypes.h; some servers send 0x100 (see is_unrecognized)
};

inline constexpr std::size_t kHeaderBytes = 4;
inline constexpr std::size_t kMaxPayloadBytes = 65503;  // 65535 - IP - UDP - NatNet header
inline constexpr std::size_t kRigidBodyRecordBytes = 38;
inline constexpr std::size_t kLabeledMarkerBytes = 26;
inline constexpr std::size_t kServerInfoBytes = 279;

struct Version {
  std::uint8_t major = 0, minor = 0, build = 0, revision = 0;
  // 4.1 and later carry an int32 byte count after every section count.
  bool has_section_sizes() const { return major > 4 || (major == 4 && minor >= 1); }
  bool at_least(int maj, int min) const { return major > maj || (major == maj && minor >= min); }
  std::string str() const;
  friend bool operator==(const Version&, const Version&) = default;
};

// Throws DecodeError unless the frame layout of v is one this codec knows (3.0 <= v < 5).
void check_supported(Version v);

struct Packet {
  std::uint16_t id = 0;
  std::span<const std::uint8_t> payload;
};
// Header check: at least 4 bytes, nDataBytes <= kMaxPayloadBytes and equal to the bytes that
// follow.
Packet decode_packet(std::span<const std::uint8_t> datagram);
bool is_unrecognized(std::uint16_t id);  // 100 or 0x100

struct ServerInfo {
  std::string app_name = "Motive";
  std::array<std::uint8_t, 4> app_version{3, 0, 0, 0};
  Version natnet{4, 1, 0, 0};
  std::uint64_t clock_hz = 10'000'000;  // HighResClockFrequency: ticks per second
  std::uint16_t data_port = 1511;
  bool multicast = false;
  std::array<std::uint8_t, 4> multicast_group{239, 255, 42, 99};
};
ServerInfo decode_server_info(std::span<const std::uint8_t> payload);

struct Vec3f {
  float x = 0, y = 0, z = 0;
  friend bool operator==(const Vec3f&, const Vec3f&) = default;
};

struct RigidBody {
  std::int32_t id = 0;
  float x = 0, y = 0, z = 0;             // m, Motive frame
  float qx = 0, qy = 0, qz = 0, qw = 1;  // orientation quaternion
  float mean_error = 0;                  // m
  std::int16_t params = 0;               // bit 0: tracked this frame
  bool tracked() const { return (params & 0x01) != 0; }
  friend bool operator==(const RigidBody&, const RigidBody&) = default;
};

struct MarkerSet {
  std::string name;
  std::vector<Vec3f> markers;
  friend bool operator==(const MarkerSet&, const MarkerSet&) = default;
};
struct Skeleton {
  std::int32_t id = 0;
  std::vector<RigidBody> bodies;
  friend bool operator==(const Skeleton&, const Skeleton&) = default;
};
struct LabeledMarker {
  std::int32_t id = 0;
  Vec3f pos;
  float size = 0;
  std::int16_t params = 0;
  float residual = 0;
  friend bool operator==(const LabeledMarker&, const LabeledMarker&) = default;
};
struct Asset {  // 4.1 and later
  std::int32_t id = 0;
  std::vector<RigidBody> bodies;
  std::vector<LabeledMarker> markers;
  friend bool operator==(const Asset&, const Asset&) = default;
};
struct AnalogDevice {  // force plates and devices share this layout
  std::int32_t id = 0;
  std::vector<std::vector<float>> channels;
  friend bool operator==(const AnalogDevice&, const AnalogDevice&) = default;
};

struct Frame {
  std::int32_t frame_number = 0;
  std::vector<MarkerSet> marker_sets;
  std::vector<Vec3f> other_markers;
  std::vector<RigidBody> rigid_bodies;
  std::vector<Skeleton> skeletons;
  std::vector<Asset> assets;  // empty below 4.1 (not on the wire)
  std::vector<LabeledMarker> labeled_markers;
  std::vector<AnalogDevice> force_plates, devices;
  std::uint32_t timecode = 0, timecode_sub = 0;
  double software_timestamp = 0;  // s since Motive started
  std::uint64_t mid_exposure_ticks = 0, data_received_ticks = 0, transmit_ticks = 0;
  bool has_precision_timestamp = false;  // the 54-byte suffix
  std::uint32_t precision_s = 0, precision_fraction = 0;
  std::int16_t frame_params = 0;
  friend bool operator==(const Frame&, const Frame&) = default;
};

// Payload of NAT_FRAMEOFDATA laid out as version v (3.x, 4.0, 4.1+).
Frame decode_frame(std::span<const std::uint8_t> payload, Version v);

struct RigidBodyDescription {
  std::string name;
  std::int32_t id = 0, parent_id = -1;
  Vec3f offset;
  std::array<float, 4> orientation_offset{0, 0, 0, 1};  // on the wire from 4.2
  std::vector<Vec3f> marker_offsets;
  friend bool operator==(const RigidBodyDescription&, const RigidBodyDescription&) = default;
};
struct ModelDef {
  std::vector<RigidBodyDescription> rigid_bodies;
  std::vector<std::string> marker_set_names;
  int skipped_datasets = 0;  // other types, skipped by their byte size (4.1+)
};
// Payload of NAT_MODELDEF laid out as version v. Below 4.1 only marker sets and rigid bodies can
// be walked (no byte sizes); another type is an error.
ModelDef decode_model_def(std::span<const std::uint8_t> payload, Version v);
// Id of the rigid body called name; throws std::runtime_error listing the names present.
std::int32_t rigid_body_id(const ModelDef& def, const std::string& name);

// Text of a NAT_RESPONSE / NAT_MESSAGESTRING payload (4 bytes: the int32 result as a number).
std::string decode_response(std::span<const std::uint8_t> payload);

// ---- encoders (whole datagrams, header included) ----
std::vector<std::uint8_t> encode_packet(MessageId id, std::span<const std::uint8_t> payload);
std::vector<std::uint8_t> encode_connect(Version requested);  // 0.0.0.0 = the server's own
std::vector<std::uint8_t> encode_empty(MessageId id);         // keep-alive, model-def request
std::vector<std::uint8_t> encode_request(const std::string& command);
std::vector<std::uint8_t> encode_response(const std::string& text);
std::vector<std::uint8_t> encode_server_info(const ServerInfo& info);
std::vector<std::uint8_t> encode_frame(const Frame& frame, Version v);
// Model definitions: marker sets (with no markers) first, then the rigid bodies; plus, from 4.1,
// `opaque_datasets` datasets of an unknown type (7) that a client must skip by their size.
std::vector<std::uint8_t> encode_model_def(const ModelDef& def, Version v, int opaque_datasets = 0);

}  // namespace prefpush::hw::robot::natnet
