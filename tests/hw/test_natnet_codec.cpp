// NatNet codec: hand-built byte vectors at the offsets of hw-protocols.md §1.5 (3.x and 4.1),
// round trips through the encoder for every layout, and truncated / garbage / oversized packets.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "robot/natnet_codec.hpp"

using namespace prefpush::hw::robot;
using namespace prefpush::hw::robot::natnet;

namespace {

template <typename T>
void put_at(std::vector<std::uint8_t>& b, std::size_t at, T v) {
  ASSERT_LE(at + sizeof(T), b.size());
  std::memcpy(b.data() + at, &v, sizeof(T));
}

// One rigid body (id 3, tracked), every other count 0, laid out by hand from the worked example.
std::vector<std::uint8_t> hand_built_frame(bool v41) {
  const std::size_t total = v41 ? 164 : 120;
  std::vector<std::uint8_t> b(total, 0);
  put_at<std::uint16_t>(b, 0, 7);
  put_at<std::uint16_t>(b, 2, static_cast<std::uint16_t>(total - 4));
  put_at<std::int32_t>(b, 4, 1234);  // frame number
  const std::size_t rb_cnt = v41 ? 24 : 16, rb = v41 ? 32 : 20;
  put_at<std::int32_t>(b, rb_cnt, 1);
  if (v41) put_at<std::int32_t>(b, 28, 38);
  put_at<std::int32_t>(b, rb, 3);
  const float vals[] = {0.1f, 0.2f, 0.3f, 0.f, 0.f, 0.38268343f, 0.92387953f, 0.0002f};
  for (int i = 0; i < 8; ++i) put_at<float>(b, rb + 4 + 4 * i, vals[i]);
  put_at<std::int16_t>(b, rb + 36, 1);
  const std::size_t suffix = v41 ? 110 : 74;
  put_at<double>(b, suffix + 8, 12.5);                      // software timestamp
  put_at<std::uint64_t>(b, suffix + 16, 5'000'000);         // mid-exposure
  if (v41) put_at<std::uint32_t>(b, suffix + 40, 7);        // precision seconds
  put_at<std::int16_t>(b, suffix + (v41 ? 48 : 40), 0x01);  // frame params
  return b;
}

Frame rich_frame(Version v) {
  Frame f;
  f.frame_number = 99;
  f.marker_sets = {{"block", {{1, 2, 3}, {4, 5, 6}}}, {"all", {}}};
  f.other_markers = {{7, 8, 9}};
  f.rigid_bodies = {{1, 0.1f, 0.2f, 0.3f, 0, 0, 0, 1, 0.001f, 1}, {2, 1, 2, 3, 0, 0, 1, 0, 0, 0}};
  f.skeletons = {{5, {{10, 1, 1, 1, 0, 0, 0, 1, 0, 1}}}};
  if (v.has_section_sizes())
    f.assets = {{8, {{11, 0, 0, 0, 0, 0, 0, 1, 0, 1}}, {{12, {1, 1, 1}, 0.01f, 2, 0.1f}}}};
  f.labeled_markers = {{20, {1, 2, 3}, 0.02f, 4, 0.3f}, {21, {4, 5, 6}, 0.02f, 0, 0.f}};
  f.force_plates = {{1, {{1, 2, 3}, {4}}}};
  f.devices = {{2, {{}}}};
  f.timecode = 11;
  f.timecode_sub = 12;
  f.software_timestamp = 3.25;
  f.mid_exposure_ticks = 100;
  f.data_received_ticks = 200;
  f.transmit_ticks = 300;
  f.has_precision_timestamp = v.has_section_sizes();
  if (f.has_precision_timestamp) {
    f.precision_s = 77;
    f.precision_fraction = 88;
  }
  f.frame_params = 2;
  return f;
}

const Version kVersions[] = {{3, 0, 0, 0}, {3, 1, 0, 0}, {4, 0, 0, 0}, {4, 1, 0, 0}, {4, 2, 0, 0}};

}  // namespace

TEST(NatNetCodec, HandBuiltFrame3x) {
  const auto bytes = hand_built_frame(false);
  const Packet p = decode_packet(bytes);
  EXPECT_EQ(p.id, 7);
  const Frame f = decode_frame(p.payload, {3, 1, 0, 0});
  EXPECT_EQ(f.frame_number, 1234);
  ASSERT_EQ(f.rigid_bodies.size(), 1u);
  const auto& rb = f.rigid_bodies[0];
  EXPECT_EQ(rb.id, 3);
  EXPECT_FLOAT_EQ(rb.x, 0.1f);
  EXPECT_FLOAT_EQ(rb.z, 0.3f);
  EXPECT_FLOAT_EQ(rb.qz, 0.38268343f);
  EXPECT_FLOAT_EQ(rb.qw, 0.92387953f);
  EXPECT_FLOAT_EQ(rb.mean_error, 0.0002f);
  EXPECT_TRUE(rb.tracked());
  EXPECT_DOUBLE_EQ(f.software_timestamp, 12.5);
  EXPECT_EQ(f.mid_exposure_ticks, 5'000'000u);
  EXPECT_FALSE(f.has_precision_timestamp);
  EXPECT_EQ(f.frame_params, 1);
  // The same bytes under the encoder.
  EXPECT_EQ(encode_frame(f, {3, 1, 0, 0}), bytes);
}

TEST(NatNetCodec, HandBuiltFrame41) {
  const auto bytes = hand_built_frame(true);
  const Frame f = decode_frame(decode_packet(bytes).payload, {4, 1, 0, 0});
  ASSERT_EQ(f.rigid_bodies.size(), 1u);
  EXPECT_EQ(f.rigid_bodies[0].id, 3);
  EXPECT_FLOAT_EQ(f.rigid_bodies[0].y, 0.2f);
  EXPECT_TRUE(f.has_precision_timestamp);
  EXPECT_EQ(f.precision_s, 7u);  // PY43 misreads this word as params (hw-protocols.md §1.5 (a))
  EXPECT_EQ(f.frame_params, 1);
  EXPECT_EQ(encode_frame(f, {4, 1, 0, 0}), bytes);
}

TEST(NatNetCodec, UntrackedBodyIsFlagged) {
  auto bytes = hand_built_frame(false);
  put_at<std::int16_t>(bytes, 56, 0);
  EXPECT_FALSE(decode_frame(decode_packet(bytes).payload, {3, 0, 0, 0}).rigid_bodies[0].tracked());
}

TEST(NatNetCodec, Frame40With54ByteSuffixIsAccepted) {
  // The Blender plugin writes precision timestamps for 4.0 too; the rule reads them by length.
  Frame f = rich_frame({4, 1, 0, 0});
  f.assets.clear();
  auto with_ts = encode_frame(f, {4, 0, 0, 0});
  // Insert the 8 precision bytes before frame params + end tag (the last 6 bytes).
  with_ts.insert(with_ts.end() - 6, 8, std::uint8_t{1});
  put_at<std::uint16_t>(with_ts, 2, static_cast<std::uint16_t>(with_ts.size() - 4));
  const Frame g = decode_frame(decode_packet(with_ts).payload, {4, 0, 0, 0});
  EXPECT_TRUE(g.has_precision_timestamp);
  EXPECT_EQ(g.rigid_bodies, f.rigid_bodies);
}

TEST(NatNetCodec, FrameRoundTripEveryVersionSkipsOtherSections) {
  for (const Version v : kVersions) {
    SCOPED_TRACE(v.str());
    const Frame f = rich_frame(v);
    const auto bytes = encode_frame(f, v);
    const Frame g = decode_frame(decode_packet(bytes).payload, v);
    EXPECT_EQ(g, f);
  }
}

TEST(NatNetCodec, WrongVersionLayoutIsAnErrorNotGarbage) {
  // A 4.1 frame read as 3.1 (and the reverse) must not yield a plausible frame.
  const Frame f = rich_frame({4, 1, 0, 0});
  const auto b41 = encode_frame(f, {4, 1, 0, 0});
  EXPECT_THROW(decode_frame(decode_packet(b41).payload, {3, 1, 0, 0}), DecodeError);
  Frame f3 = rich_frame({3, 1, 0, 0});
  const auto b31 = encode_frame(f3, {3, 1, 0, 0});
  EXPECT_THROW(decode_frame(decode_packet(b31).payload, {4, 1, 0, 0}), DecodeError);
}

TEST(NatNetCodec, UnsupportedVersionsAreRefused) {
  const auto bytes = hand_built_frame(false);
  EXPECT_THROW(decode_frame(decode_packet(bytes).payload, {2, 9, 0, 0}), DecodeError);
  EXPECT_THROW(decode_frame(decode_packet(bytes).payload, {5, 0, 0, 0}), DecodeError);
}

TEST(NatNetCodec, EveryTruncationIsAClearError) {
  for (const Version v : kVersions) {
    const auto bytes = encode_frame(rich_frame(v), v);
    const std::span<const std::uint8_t> payload(bytes.data() + 4, bytes.size() - 4);
    for (std::size_t n = 0; n < payload.size(); ++n) {
      // Copy into an exact-size buffer so ASan sees any read past the end.
      std::vector<std::uint8_t> cut(payload.begin(), payload.begin() + static_cast<long>(n));
      EXPECT_THROW(decode_frame(cut, v), DecodeError) << v.str() << " length " << n;
    }
  }
}

TEST(NatNetCodec, GarbageCountsAndRandomBytesNeverReadOutOfBounds) {
  std::mt19937 rng(42);
  int decoded = 0, refused = 0;
  for (const Version v : kVersions) {
    const auto good = encode_frame(rich_frame(v), v);
    for (int trial = 0; trial < 2000; ++trial) {
      std::vector<std::uint8_t> b(good.begin() + 4, good.end());
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < flips; ++k) b[rng() % b.size()] = static_cast<std::uint8_t>(rng());
      try {
        decode_frame(b, v);
        ++decoded;
      } catch (const DecodeError&) {
        ++refused;
      }
    }
    for (int trial = 0; trial < 500; ++trial) {
      std::vector<std::uint8_t> b(rng() % 400);
      for (auto& x : b) x = static_cast<std::uint8_t>(rng());
      try {
        decode_frame(b, v);
        ++decoded;
      } catch (const DecodeError&) {
        ++refused;
      }
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_EQ(decoded + refused, 5 * 2500);
}

TEST(NatNetCodec, HugeCountsAreRefusedBeforeAllocating) {
  auto bytes = hand_built_frame(false);
  put_at<std::int32_t>(bytes, 16, 0x7fffffff);
  try {
    decode_frame(decode_packet(bytes).payload, {3, 1, 0, 0});
    FAIL();
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("rigid body count"), std::string::npos) << e.what();
  }
  put_at<std::int32_t>(bytes, 16, -1);
  EXPECT_THROW(decode_frame(decode_packet(bytes).payload, {3, 1, 0, 0}), DecodeError);
}

TEST(NatNetCodec, SectionSizeMismatchIsReported) {
  auto bytes = hand_built_frame(true);
  put_at<std::int32_t>(bytes, 28, 40);  // rigid-body section claims 40 bytes, records use 38
  try {
    decode_frame(decode_packet(bytes).payload, {4, 1, 0, 0});
    FAIL();
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("declares 40"), std::string::npos) << e.what();
  }
}

TEST(NatNetCodec, PacketHeaderChecks) {
  EXPECT_THROW(decode_packet(std::vector<std::uint8_t>{7, 0, 0}), DecodeError);
  std::vector<std::uint8_t> over(4, 0);
  put_at<std::uint16_t>(over, 2, 65504);
  try {
    decode_packet(over);
    FAIL();
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("oversized"), std::string::npos);
  }
  std::vector<std::uint8_t> mismatch{7, 0, 5, 0, 1, 2};
  EXPECT_THROW(decode_packet(mismatch), DecodeError);
  const std::vector<std::uint8_t> huge(natnet::kMaxPayloadBytes + 1);
  EXPECT_THROW(encode_packet(MessageId::message_string, huge), std::invalid_argument);
  EXPECT_TRUE(is_unrecognized(100));
  EXPECT_TRUE(is_unrecognized(256));
  EXPECT_FALSE(is_unrecognized(7));
}

TEST(NatNetCodec, ServerInfoRoundTripAndLength) {
  ServerInfo s;
  s.app_name = "Motive";
  s.natnet = {4, 2, 0, 0};
  s.clock_hz = 3'000'000'000ULL;
  s.data_port = 4321;
  s.multicast = true;
  const auto bytes = encode_server_info(s);
  EXPECT_EQ(bytes.size(), 4 + kServerInfoBytes);
  const Packet p = decode_packet(bytes);
  EXPECT_EQ(p.id, 1);
  const ServerInfo t = decode_server_info(p.payload);
  EXPECT_EQ(t.app_name, "Motive");
  EXPECT_EQ(t.natnet, s.natnet);
  EXPECT_EQ(t.clock_hz, s.clock_hz);
  EXPECT_EQ(t.data_port, 4321);
  EXPECT_TRUE(t.multicast);
  EXPECT_EQ(t.multicast_group, s.multicast_group);
  EXPECT_THROW(decode_server_info(p.payload.first(200)), DecodeError);
}

TEST(NatNetCodec, ConnectCarriesRequestedVersion) {
  const auto bytes = encode_connect({4, 1, 0, 0});
  const Packet p = decode_packet(bytes);
  EXPECT_EQ(p.id, 0);
  ASSERT_EQ(p.payload.size(), 269u);
  EXPECT_EQ(p.payload[265], 4);
  EXPECT_EQ(p.payload[266], 1);
  EXPECT_EQ(decode_packet(encode_empty(MessageId::keep_alive)).payload.size(), 0u);
  EXPECT_EQ(decode_response(decode_packet(encode_response("Bitstream,4.1")).payload),
            "Bitstream,4.1");
  const std::vector<std::uint8_t> code{0, 0, 0, 0};
  EXPECT_EQ(decode_response(code), "0");
}

TEST(NatNetCodec, ModelDefRoundTripEveryVersion) {
  ModelDef def;
  def.marker_set_names = {"block", "all"};
  RigidBodyDescription block;
  block.name = "block";
  block.id = 7;
  block.offset = {0.01f, 0, 0};
  block.orientation_offset = {0, 0, 0, 1};
  block.marker_offsets = {{0.01f, 0, 0}, {0, 0.02f, 0}, {0, 0, 0.03f}};
  RigidBodyDescription pusher{"pusher", 9, -1, {}, {0, 0, 0, 1}, {}};
  def.rigid_bodies = {block, pusher};
  for (const Version v : kVersions) {
    SCOPED_TRACE(v.str());
    const int opaque = v.has_section_sizes() ? 2 : 0;
    const auto bytes = encode_model_def(def, v, opaque);
    const ModelDef got = decode_model_def(decode_packet(bytes).payload, v);
    EXPECT_EQ(got.rigid_bodies, def.rigid_bodies);
    EXPECT_EQ(got.marker_set_names, def.marker_set_names);
    EXPECT_EQ(got.skipped_datasets, opaque);
    EXPECT_EQ(rigid_body_id(got, "block"), 7);
    EXPECT_EQ(rigid_body_id(got, "pusher"), 9);
    EXPECT_THROW(rigid_body_id(got, "cup"), std::runtime_error);
    // Truncations of the model definitions are refused as well.
    const std::span<const std::uint8_t> payload(bytes.data() + 4, bytes.size() - 4);
    for (std::size_t n = 0; n < payload.size(); ++n) {
      std::vector<std::uint8_t> cut(payload.begin(), payload.begin() + static_cast<long>(n));
      EXPECT_THROW(decode_model_def(cut, v), DecodeError) << n;
    }
  }
}

TEST(NatNetCodec, ModelDef42ReadAs41FailsClearly) {
  // The 4.2 orientation offset breaks older parsers (python-natnet-client#5): sizes catch it.
  ModelDef def;
  def.rigid_bodies = {{"block", 1, -1, {}, {0, 0, 0, 1}, {{0, 0, 0}}}};
  const auto bytes = encode_model_def(def, {4, 2, 0, 0});
  EXPECT_THROW(decode_model_def(decode_packet(bytes).payload, {4, 1, 0, 0}), DecodeError);
}

TEST(NatNetCodec, UnknownDatasetBefore41IsAnError) {
  ByteWriter w;
  w.put(std::int32_t{1});
  w.put(std::int32_t{5});  // camera
  w.put_zeros(20);
  EXPECT_THROW(decode_model_def(w.bytes(), {3, 1, 0, 0}), DecodeError);
}
