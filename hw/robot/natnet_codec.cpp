#include "robot/natnet_codec.hpp"

#include <algorithm>
#include <stdexcept>

namespace prefpush::hw::robot::natnet {
namespace {

std::string section_message(const char* what, std::size_t declared, std::size_t used) {
  return std::string("bad packet: ") + what + " section declares " + std::to_string(declared) +
         " bytes but its records use " + std::to_string(used);
}

// A counted section: "cnt" and, from 4.1, its byte size; the size is checked against the bytes
// left and, once the records are read, against the bytes they used.
class Section {
 public:
  Section(ByteReader& r, Version v, const char* what, std::size_t min_record_bytes)
      : r_(r), what_(what) {
    count_ = r.read_count(what, min_record_bytes);
    if (v.has_section_sizes()) {
      const auto size = r.read<std::int32_t>(what);
      if (size < 0 || static_cast<std::size_t>(size) > r.remaining())
        throw DecodeError(std::string("bad packet: ") + what + " section size " +
                          std::to_string(size) + " exceeds the " + std::to_string(r.remaining()) +
                          " bytes left");
      declared_ = static_cast<std::size_t>(size);
      sized_ = true;
    }
    start_ = r.offset();
  }
  std::size_t count() const { return count_; }
  void finish() const {
    const auto used = r_.offset() - start_;
    if (sized_ && used != declared_) throw DecodeError(section_message(what_, declared_, used));
  }

 private:
  ByteReader& r_;
  const char* what_;
  std::size_t count_ = 0, declared_ = 0, start_ = 0;
  bool sized_ = false;
};

Vec3f read_vec3(ByteReader& r, const char* what) {
  r.need(12, what);
  Vec3f p;
  p.x = r.read<float>(what);
  p.y = r.read<float>(what);
  p.z = r.read<float>(what);
  return p;
}

RigidBody read_rigid_body(ByteReader& r) {
  r.need(kRigidBodyRecordBytes, "rigid body");
  RigidBody b;
  b.id = r.read<std::int32_t>("rigid body id");
  b.x = r.read<float>("rigid body x");
  b.y = r.read<float>("rigid body y");
  b.z = r.read<float>("rigid body z");
  b.qx = r.read<float>("rigid body qx");
  b.qy = r.read<float>("rigid body qy");
  b.qz = r.read<float>("rigid body qz");
  b.qw = r.read<float>("rigid body qw");
  b.mean_error = r.read<float>("rigid body error");
  b.params = r.read<std::int16_t>("rigid body params");
  return b;
}

LabeledMarker read_labeled_marker(ByteReader& r) {
  r.need(kLabeledMarkerBytes, "labeled marker");
  LabeledMarker m;
  m.id = r.read<std::int32_t>("marker id");
  m.pos = read_vec3(r, "marker position");
  m.size = r.read<float>("marker size");
  m.params = r.read<std::int16_t>("marker params");
  m.residual = r.read<float>("marker residual");
  return m;
}

std::vector<AnalogDevice> read_analog_section(ByteReader& r, Version v, const char* what) {
  Section s(r, v, what, 8);
  std::vector<AnalogDevice> out(s.count());
  for (auto& dev : out) {
    dev.id = r.read<std::int32_t>(what);
    dev.channels.resize(r.read_count("analog channel count", 4));
    for (auto& ch : dev.channels) {
      ch.resize(r.read_count("analog frame count", 4));
      for (auto& f : ch) f = r.read<float>("analog value");
    }
  }
  s.finish();
  return out;
}

void write_rigid_body(ByteWriter& w, const RigidBody& b) {
  w.put(b.id);
  for (float f : {b.x, b.y, b.z, b.qx, b.qy, b.qz, b.qw, b.mean_error}) w.put(f);
  w.put(b.params);
}

void write_vec3(ByteWriter& w, const Vec3f& p) {
  w.put(p.x);
  w.put(p.y);
  w.put(p.z);
}

void write_labeled_marker(ByteWriter& w, const LabeledMarker& m) {
  w.put(m.id);
  write_vec3(w, m.pos);
  w.put(m.size);
  w.put(m.params);
  w.put(m.residual);
}

// Writes "cnt [bytes]" and returns the offset of the byte count (patched by end_section).
std::size_t begin_section(ByteWriter& w, Version v, std::size_t count) {
  w.put(static_cast<std::int32_t>(count));
  const auto at = w.size();
  if (v.has_section_sizes()) w.put(std::int32_t{0});
  return at;
}
void end_section(ByteWriter& w, Version v, std::size_t size_at) {
  if (v.has_section_sizes())
    w.patch(size_at, static_cast<std::int32_t>(w.size() - size_at - sizeof(std::int32_t)));
}

void write_analog_section(ByteWriter& w, Version v, const std::vector<AnalogDevice>& devs) {
  const auto at = begin_section(w, v, devs.size());
  for (const auto& dev : devs) {
    w.put(dev.id);
    w.put(static_cast<std::int32_t>(dev.channels.size()));
    for (const auto& ch : dev.channels) {
      w.put(static_cast<std::int32_t>(ch.size()));
      for (float f : ch) w.put(f);
    }
  }
  end_section(w, v, at);
}

}  // namespace

std::string Version::str() const {
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(build) + "." +
         std::to_string(revision);
}

void check_supported(Version v) {
  if (v.major < 3 || v.major > 4)
    throw DecodeError("unsupported NatNet version " + v.str() + " (this client reads 3.x and 4.x)");
}

Packet decode_packet(std::span<const std::uint8_t> datagram) {
  ByteReader r(datagram);
  Packet p;
  p.id = r.read<std::uint16_t>("message id");
  const auto n = r.read<std::uint16_t>("payload size");
  if (n > kMaxPayloadBytes)
    throw DecodeError("oversized packet: payload size " + std::to_string(n) + " exceeds " +
                      std::to_string(kMaxPayloadBytes));
  if (n != r.remaining())
    throw DecodeError("bad packet: header announces " + std::to_string(n) +
                      " payload bytes, datagram carries " + std::to_string(r.remaining()));
  p.payload = datagram.subspan(kHeaderBytes);
  return p;
}

bool is_unrecognized(std::uint16_t id) {
  return id == 100 || id == 0x100;
}

ServerInfo decode_server_info(std::span<const std::uint8_t> payload) {
  if (payload.size() != kServerInfoBytes)
    throw DecodeError("bad server info: " + std::to_string(payload.size()) + " bytes, expected " +
                      std::to_string(kServerInfoBytes) + " (NatNet 3.0+ server)");
  ByteReader r(payload);
  ServerInfo s;
  s.app_name = r.read_fixed_string(256, "application name");
  for (auto& b : s.app_version) b = r.read<std::uint8_t>("application version");
  s.natnet.major = r.read<std::uint8_t>("natnet version");
  s.natnet.minor = r.read<std::uint8_t>("natnet version");
  s.natnet.build = r.read<std::uint8_t>("natnet version");
  s.natnet.revision = r.read<std::uint8_t>("natnet version");
  s.clock_hz = r.read<std::uint64_t>("clock frequency");
  s.data_port = r.read<std::uint16_t>("data port");
  s.multicast = r.read<std::uint8_t>("multicast flag") != 0;
  for (auto& b : s.multicast_group) b = r.read<std::uint8_t>("multicast group");
  return s;
}

Frame decode_frame(std::span<const std::uint8_t> payload, Version v) {
  check_supported(v);
  ByteReader r(payload);
  Frame f;
  f.frame_number = r.read<std::int32_t>("frame number");
  {
    Section s(r, v, "marker set count", 5);  // empty name + int32 count
    f.marker_sets.resize(s.count());
    for (auto& set : f.marker_sets) {
      set.name = r.read_cstring("marker set name");
      set.markers.resize(r.read_count("marker count", 12));
      for (auto& m : set.markers) m = read_vec3(r, "marker");
    }
    s.finish();
  }
  {
    Section s(r, v, "other marker count", 12);
    f.other_markers.resize(s.count());
    for (auto& m : f.other_markers) m = read_vec3(r, "other marker");
    s.finish();
  }
  {
    Section s(r, v, "rigid body count", kRigidBodyRecordBytes);
    f.rigid_bodies.resize(s.count());
    for (auto& b : f.rigid_bodies) b = read_rigid_body(r);
    s.finish();
  }
  {
    Section s(r, v, "skeleton count", 8);
    f.skeletons.resize(s.count());
    for (auto& sk : f.skeletons) {
      sk.id = r.read<std::int32_t>("skeleton id");
      sk.bodies.resize(r.read_count("skeleton rigid body count", kRigidBodyRecordBytes));
      for (auto& b : sk.bodies) b = read_rigid_body(r);
    }
    s.finish();
  }
  if (v.has_section_sizes()) {
    Section s(r, v, "asset count", 12);
    f.assets.resize(s.count());
    for (auto& a : f.assets) {
      a.id = r.read<std::int32_t>("asset id");
      a.bodies.resize(r.read_count("asset rigid body count", kRigidBodyRecordBytes));
      for (auto& b : a.bodies) b = read_rigid_body(r);
      a.markers.resize(r.read_count("asset marker count", kLabeledMarkerBytes));
      for (auto& m : a.markers) m = read_labeled_marker(r);
    }
    s.finish();
  }
  {
    Section s(r, v, "labeled marker count", kLabeledMarkerBytes);
    f.labeled_markers.resize(s.count());
    for (auto& m : f.labeled_markers) m = read_labeled_marker(r);
    s.finish();
  }
  f.force_plates = read_analog_section(r, v, "force plate count");
  f.devices = read_analog_section(r, v, "device count");

  // Suffix: 46 bytes (3.x), 54 with the precision timestamp (4.1+); 4.0 may be either, since the
  // samples disagree there (hw-protocols.md §1.5), so it is decided by the bytes left.
  const auto left = r.remaining();
  const std::size_t expected = v.has_section_sizes() ? 54 : 46;
  const bool ok = left == expected || (v.major == 4 && v.minor == 0 && left == 54);
  if (!ok)
    throw DecodeError("bad frame suffix: " + std::to_string(left) +
                      " bytes after the device section, expected " + std::to_string(expected) +
                      " for NatNet " + v.str());
  f.timecode = r.read<std::uint32_t>("timecode");
  f.timecode_sub = r.read<std::uint32_t>("timecode sub-frame");
  f.software_timestamp = r.read<double>("software timestamp");
  f.mid_exposure_ticks = r.read<std::uint64_t>("mid-exposure timestamp");
  f.data_received_ticks = r.read<std::uint64_t>("data-received timestamp");
  f.transmit_ticks = r.read<std::uint64_t>("transmit timestamp");
  if (left == 54) {
    f.has_precision_timestamp = true;
    f.precision_s = r.read<std::uint32_t>("precision timestamp");
    f.precision_fraction = r.read<std::uint32_t>("precision timestamp fraction");
  }
  f.frame_params = r.read<std::int16_t>("frame params");
  r.read<std::int32_t>("end-of-data tag");
  return f;
}

ModelDef decode_model_def(std::span<const std::uint8_t> payload, Version v) {
  check_supported(v);
  ByteReader r(payload);
  ModelDef def;
  const auto n = r.read_count("dataset count", 4);
  for (std::size_t i = 0; i < n; ++i) {
    const auto type = r.read<std::int32_t>("dataset type");
    std::size_t size = 0;
    if (v.has_section_sizes()) {
      const auto s = r.read<std::int32_t>("dataset size");
      if (s < 0 || static_cast<std::size_t>(s) > r.remaining())
        throw DecodeError("bad model definitions: dataset " + std::to_string(i) + " size " +
                          std::to_string(s) + " exceeds the " + std::to_string(r.remaining()) +
                          " bytes left");
      size = static_cast<std::size_t>(s);
    }
    const auto start = r.offset();
    if (type == 0) {  // marker set: name, n, n names
      def.marker_set_names.push_back(r.read_cstring("marker set name"));
      const auto m = r.read_count("marker set marker count", 1);
      for (std::size_t k = 0; k < m; ++k) r.read_cstring("marker name");
    } else if (type == 1) {
      RigidBodyDescription d;
      d.name = r.read_cstring("rigid body name");
      d.id = r.read<std::int32_t>("rigid body id");
      d.parent_id = r.read<std::int32_t>("rigid body parent id");
      d.offset = read_vec3(r, "rigid body offset");
      if (v.at_least(4, 2))
        for (auto& q : d.orientation_offset) q = r.read<float>("rigid body orientation offset");
      const auto m = r.read_count("rigid body marker count", 16);
      d.marker_offsets.resize(m);
      for (auto& p : d.marker_offsets) p = read_vec3(r, "marker offset");
      r.skip(4 * m, "marker active labels");
      if (v.at_least(4, 0))
        for (std::size_t k = 0; k < m; ++k) r.read_cstring("marker name");
      def.rigid_bodies.push_back(std::move(d));
    } else if (v.has_section_sizes()) {
      r.skip(size, "dataset");
      ++def.skipped_datasets;
    } else {
      throw DecodeError("cannot skip model dataset of type " + std::to_string(type) +
                        " before NatNet 4.1 (no dataset sizes); server version " + v.str());
    }
    const auto used = r.offset() - start;
    if (v.has_section_sizes() && used != size)
      throw DecodeError("bad model definitions: dataset " + std::to_string(i) + " declares " +
                        std::to_string(size) + " bytes but uses " + std::to_string(used));
  }
  return def;
}

std::int32_t rigid_body_id(const ModelDef& def, const std::string& name) {
  std::string names;
  for (const auto& d : def.rigid_bodies) {
    if (d.name == name) return d.id;
    names += (names.empty() ? "" : ", ") + d.name;
  }
  throw std::runtime_error("rigid body \"" + name + "\" not in the model definitions (present: " +
                           (names.empty() ? "none" : names) + ")");
}

std::string decode_response(std::span<const std::uint8_t> payload) {
  ByteReader r(payload);
  if (payload.size() == 4) return std::to_string(r.read<std::int32_t>("response code"));
  return r.read_cstring("response text");
}

std::vector<std::uint8_t> encode_packet(MessageId id, std::span<const std::uint8_t> payload) {
  if (payload.size() > kMaxPayloadBytes)
    throw std::invalid_argument("NatNet payload of " + std::to_string(payload.size()) +
                                " bytes exceeds " + std::to_string(kMaxPayloadBytes));
  ByteWriter w;
  w.put(static_cast<std::uint16_t>(id));
  w.put(static_cast<std::uint16_t>(payload.size()));
  w.bytes().insert(w.bytes().end(), payload.begin(), payload.end());
  return std::move(w.bytes());
}

std::vector<std::uint8_t> encode_connect(Version requested) {
  ByteWriter w;
  w.put_fixed_string("prefpush", 256);
  w.put_zeros(8);          // app and NatNet version of the client
  w.put(std::uint8_t{0});  // subscribedDataOnly
  for (auto b : {requested.major, requested.minor, requested.build, requested.revision}) w.put(b);
  return encode_packet(MessageId::connect, w.bytes());
}

std::vector<std::uint8_t> encode_empty(MessageId id) {
  return encode_packet(id, {});
}

std::vector<std::uint8_t> encode_request(const std::string& command) {
  ByteWriter w;
  w.put_cstring(command);
  return encode_packet(MessageId::request, w.bytes());
}

std::vector<std::uint8_t> encode_response(const std::string& text) {
  ByteWriter w;
  w.put_cstring(text);
  return encode_packet(MessageId::response, w.bytes());
}

std::vector<std::uint8_t> encode_server_info(const ServerInfo& s) {
  ByteWriter w;
  w.put_fixed_string(s.app_name, 256);
  for (auto b : s.app_version) w.put(b);
  for (auto b : {s.natnet.major, s.natnet.minor, s.natnet.build, s.natnet.revision}) w.put(b);
  w.put(s.clock_hz);
  w.put(s.data_port);
  w.put(static_cast<std::uint8_t>(s.multicast ? 1 : 0));
  for (auto b : s.multicast_group) w.put(b);
  return encode_packet(MessageId::server_info, w.bytes());
}

std::vector<std::uint8_t> encode_frame(const Frame& f, Version v) {
  check_supported(v);
  ByteWriter w;
  w.put(f.frame_number);
  auto at = begin_section(w, v, f.marker_sets.size());
  for (const auto& set : f.marker_sets) {
    w.put_cstring(set.name);
    w.put(static_cast<std::int32_t>(set.markers.size()));
    for (const auto& m : set.markers) write_vec3(w, m);
  }
  end_section(w, v, at);
  at = begin_section(w, v, f.other_markers.size());
  for (const auto& m : f.other_markers) write_vec3(w, m);
  end_section(w, v, at);
  at = begin_section(w, v, f.rigid_bodies.size());
  for (const auto& b : f.rigid_bodies) write_rigid_body(w, b);
  end_section(w, v, at);
  at = begin_section(w, v, f.skeletons.size());
  for (const auto& sk : f.skeletons) {
    w.put(sk.id);
    w.put(static_cast<std::int32_t>(sk.bodies.size()));
    for (const auto& b : sk.bodies) write_rigid_body(w, b);
  }
  end_section(w, v, at);
  if (v.has_section_sizes()) {
    at = begin_section(w, v, f.assets.size());
    for (const auto& a : f.assets) {
      w.put(a.id);
      w.put(static_cast<std::int32_t>(a.bodies.size()));
      for (const auto& b : a.bodies) write_rigid_body(w, b);
      w.put(static_cast<std::int32_t>(a.markers.size()));
      for (const auto& m : a.markers) write_labeled_marker(w, m);
    }
    end_section(w, v, at);
  }
  at = begin_section(w, v, f.labeled_markers.size());
  for (const auto& m : f.labeled_markers) write_labeled_marker(w, m);
  end_section(w, v, at);
  write_analog_section(w, v, f.force_plates);
  write_analog_section(w, v, f.devices);
  w.put(f.timecode);
  w.put(f.timecode_sub);
  w.put(f.software_timestamp);
  w.put(f.mid_exposure_ticks);
  w.put(f.data_received_ticks);
  w.put(f.transmit_ticks);
  if (v.has_section_sizes()) {
    w.put(f.precision_s);
    w.put(f.precision_fraction);
  }
  w.put(f.frame_params);
  w.put(std::int32_t{0});  // end-of-data tag
  return encode_packet(MessageId::frame_of_data, w.bytes());
}

std::vector<std::uint8_t> encode_model_def(const ModelDef& def, Version v, int opaque_datasets) {
  check_supported(v);
  ByteWriter w;
  const bool sized = v.has_section_sizes();
  const int opaque = sized ? opaque_datasets : 0;
  w.put(static_cast<std::int32_t>(def.marker_set_names.size() + def.rigid_bodies.size()) + opaque);
  auto begin = [&](std::int32_t type) {
    w.put(type);
    const auto at = w.size();
    if (sized) w.put(std::int32_t{0});
    return at;
  };
  auto end = [&](std::size_t at) {
    if (sized) w.patch(at, static_cast<std::int32_t>(w.size() - at - 4));
  };
  for (const auto& name : def.marker_set_names) {
    const auto at = begin(0);
    w.put_cstring(name);
    w.put(std::int32_t{0});
    end(at);
  }
  for (int i = 0; i < opaque; ++i) {
    const auto at = begin(7);
    w.put_zeros(static_cast<std::size_t>(13 + i));  // content the client cannot parse
    end(at);
  }
  for (const auto& d : def.rigid_bodies) {
    const auto at = begin(1);
    w.put_cstring(d.name);
    w.put(d.id);
    w.put(d.parent_id);
    write_vec3(w, d.offset);
    if (v.at_least(4, 2))
      for (float q : d.orientation_offset) w.put(q);
    w.put(static_cast<std::int32_t>(d.marker_offsets.size()));
    for (const auto& p : d.marker_offsets) write_vec3(w, p);
    for (std::size_t k = 0; k < d.marker_offsets.size(); ++k) w.put(static_cast<std::int32_t>(k));
    if (v.at_least(4, 0))
      for (std::size_t k = 0; k < d.marker_offsets.size(); ++k)
        w.put_cstring("m" + std::to_string(k));
    end(at);
  }
  return encode_packet(MessageId::model_def, w.bytes());
}

}  // namespace prefpush::hw::robot::natnet
