// NatNet client against the fake server on 127.0.0.1 (ports chosen by the OS): handshake, model
// definitions, unicast streaming with keep-alives for every layout, the bitstream request,
// multicast on lo, and the clear errors of a silent server or a missing body. Every wait is
// bounded.
#include <gtest/gtest.h>

#include <thread>

#include "robot/fake_natnet_server.hpp"
#include "robot/frame_order.hpp"
#include "robot/natnet_client.hpp"

using namespace prefpush::hw::robot;
using namespace std::chrono_literals;

namespace {

// Polls until pred() or 2 s.
template <typename Pred>
bool eventually(Pred pred) {
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (std::chrono::steady_clock::now() < deadline) {
    if (pred()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return pred();
}

NatNetClientConfig client_for(const FakeNatNetServer& server) {
  NatNetClientConfig c;
  c.server = server.command_endpoint();
  c.keepalive_period = 100ms;
  return c;
}

}  // namespace

TEST(NatNetLoopback, UnicastStreamsTheBodyForEveryLayout) {
  for (const natnet::Version v : {natnet::Version{3, 1, 0, 0}, natnet::Version{4, 0, 0, 0},
                                  natnet::Version{4, 1, 0, 0}, natnet::Version{4, 2, 0, 0}}) {
    SCOPED_TRACE(v.str());
    FakeNatNetConfig fc;
    fc.version = v;
    fc.body_id = 5;
    FakeNatNetServer server(fc);
    server.set_pose({0.1, 0.2, 0.0, 0, 0, 0.38268343, 0.92387953, true});
    NatNetClient client(client_for(server));
    client.start();
    EXPECT_EQ(client.version(), v);
    EXPECT_EQ(client.body_id(), 5);
    ASSERT_TRUE(eventually([&] { return client.frames() >= 10; }));
    const auto s = client.latest();
    ASSERT_TRUE(s.has_value());
    EXPECT_TRUE(s->present);
    EXPECT_TRUE(s->tracked);
    EXPECT_NEAR(s->x, 0.1, 1e-6);
    EXPECT_NEAR(s->qz, 0.38268343, 1e-6);
    EXPECT_EQ(client.decode_errors(), 0u);
    EXPECT_TRUE(eventually([&] { return server.keepalives() >= 2; }));
  }
}

TEST(NatNetLoopback, BitstreamRequestChangesTheLayout) {
  FakeNatNetConfig fc;
  fc.version = {4, 2, 0, 0};
  FakeNatNetServer server(fc);
  auto cfg = client_for(server);
  cfg.bitstream = {3, 1, 0, 0};
  NatNetClient client(cfg);
  client.start();
  EXPECT_EQ(client.version(), (natnet::Version{3, 1, 0, 0}));
  ASSERT_TRUE(eventually([&] { return client.frames() >= 5; }));
  EXPECT_EQ(client.decode_errors(), 0u);
}

TEST(NatNetLoopback, UntrackedAndMissingBodyAreReported) {
  FakeNatNetServer server({});
  NatNetClient client(client_for(server));
  client.start();
  ASSERT_TRUE(eventually([&] { return client.latest() && client.latest()->tracked; }));
  server.set_faults({.untracked = true});
  ASSERT_TRUE(eventually([&] { return client.latest() && !client.latest()->tracked; }));
  EXPECT_TRUE(client.latest()->present);
  server.set_faults({.omit_body = true});
  ASSERT_TRUE(eventually([&] { return client.latest() && !client.latest()->present; }));
}

TEST(NatNetLoopback, GarbageDatagramsAreCountedNotFatal) {
  FakeNatNetServer server({});
  NatNetClient client(client_for(server));
  client.start();
  server.set_faults({.garbage = true});
  ASSERT_TRUE(eventually([&] { return client.decode_errors() >= 5; }));
  server.set_faults({});
  const auto before = client.frames();
  ASSERT_TRUE(eventually([&] { return client.frames() >= before + 5; }));
}

TEST(NatNetLoopback, SilentServerFailsTheHandshakeClearly) {
  UdpSocket mute(Endpoint{"127.0.0.1", 0});
  NatNetClientConfig c;
  c.server = mute.local();
  c.handshake_timeout = 300ms;
  NatNetClient client(c);
  try {
    client.start();
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("SERVERINFO"), std::string::npos) << e.what();
  }
}

TEST(NatNetLoopback, UnknownBodyNameFailsClearly) {
  FakeNatNetServer server({});
  auto c = client_for(server);
  c.rigid_body = "cup";
  NatNetClient client(c);
  try {
    client.start();
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("block"), std::string::npos) << e.what();
  }
}

TEST(NatNetLoopback, MulticastOnLoopback) {
  // Reserve a data port: the client binds the same port with SO_REUSEADDR.
  UdpSocket reserve(Endpoint{"127.0.0.1", 0}, true);
  const auto port = reserve.local().port;
  FakeNatNetConfig fc;
  fc.multicast = true;
  fc.multicast_port = port;
  FakeNatNetServer server(fc);
  server.set_pose({0.3, 0.1, 0, 0, 0, 0, 1, true});
  auto c = client_for(server);
  c.multicast = true;
  NatNetClient client(c);
  try {
    client.start();
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << "multicast unavailable on lo: " << e.what();
  }
  if (!eventually([&] { return client.frames() >= 5; }))
    GTEST_SKIP() << "no multicast datagrams arrived on lo";
  EXPECT_NEAR(client.latest()->x, 0.3, 1e-6);
  EXPECT_EQ(server.keepalives(), 0u);  // keep-alives are unicast only
}

TEST(NatNetLoopback, FrozenFrameNumberDoesNotRefreshThePose) {
  FakeNatNetServer server({});
  NatNetClient client(client_for(server));
  client.start();
  ASSERT_TRUE(eventually([&] { return client.frames() >= 3; }));
  server.set_faults({.frozen_frame_number = true});
  std::this_thread::sleep_for(30ms);  // frames in flight
  const auto before = client.latest()->received;
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(client.latest()->received, before);
  server.set_faults({});
  ASSERT_TRUE(eventually([&] { return client.latest()->received > before; }));
}

namespace {

// A minimal Motive on its own socket: it answers the handshake and tells where the client is.
struct HandRolledMotive {
  UdpSocket socket{Endpoint{"127.0.0.1", 0}};
  Endpoint client;
  const natnet::Version version{4, 1, 0, 0};
  void serve_handshake() {
    std::vector<std::uint8_t> buf(70000);
    for (int i = 0; i < 200; ++i) {
      const auto got = socket.receive(buf, 20ms);
      if (!got) continue;
      const auto p = natnet::decode_packet(std::span(buf.data(), got->size));
      if (p.id == static_cast<std::uint16_t>(natnet::MessageId::connect)) {
        client = got->from;
        natnet::ServerInfo info;
        info.natnet = version;
        socket.send_to(got->from, natnet::encode_server_info(info));
      } else if (p.id == static_cast<std::uint16_t>(natnet::MessageId::request_model_def)) {
        natnet::ModelDef d;
        natnet::RigidBodyDescription rb;
        rb.name = "block";
        rb.id = 1;
        d.rigid_bodies = {rb};
        socket.send_to(got->from, natnet::encode_model_def(d, version));
        return;
      }
    }
  }
  std::vector<std::uint8_t> frame(std::int32_t number, float x) const {
    natnet::Frame f;
    f.frame_number = number;
    natnet::RigidBody b;
    b.id = 1;
    b.x = x;
    b.params = 1;
    b.mean_error = 0.0001f;
    f.rigid_bodies = {b};
    f.has_precision_timestamp = true;
    return natnet::encode_frame(f, version);
  }
};

}  // namespace

// Anyone on the network could send a frame to the client's port and steer the push with the
// pose it carries; replays of older frames were taken too (only an equal number was refused).
TEST(NatNetLoopback, OnlyTheServersNewerFramesAreTaken) {
  HandRolledMotive motive;
  NatNetClientConfig c;
  c.server = motive.socket.local();
  NatNetClient client(c);
  std::thread handshake([&] { motive.serve_handshake(); });
  client.start();
  handshake.join();
  motive.socket.send_to(motive.client, motive.frame(5, 0.5f));
  ASSERT_TRUE(eventually([&] { return client.frames() == 1; }));
  UdpSocket other(Endpoint{"127.0.0.2", 0});
  other.send_to(motive.client, motive.frame(9, 1.5f));
  ASSERT_TRUE(eventually([&] { return client.foreign_packets() == 1; }));
  motive.socket.send_to(motive.client, motive.frame(2, -3.0f));  // older
  motive.socket.send_to(motive.client, motive.frame(6, 0.25f));  // newer: taken
  ASSERT_TRUE(eventually([&] { return client.frames() == 2; }));
  const auto s = client.latest();
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->frame, 6);
  EXPECT_NEAR(s->x, 0.25, 1e-6);
}

TEST(FrameOrder, RefusesRepeatedOlderAndStrayOldFrames) {
  FrameOrder o;
  EXPECT_TRUE(o.accept(100000));
  EXPECT_FALSE(o.accept(100000));  // duplicate
  EXPECT_FALSE(o.accept(99990));   // reordered
  EXPECT_TRUE(o.accept(100003));   // frames dropped in between
  // Stray old datagrams (a replay from long ago), even many, that do not count up as a stream.
  for (int i = 0; i < 3 * FrameOrder::kRestartRun; ++i) EXPECT_FALSE(o.accept(5 + (i % 2)));
  EXPECT_EQ(o.restarts(), 0u);
  EXPECT_TRUE(o.accept(100004));
}

TEST(FrameOrder, TakesACountingStreamFarBelowTheLastFrameAsARestart) {
  FrameOrder o;
  EXPECT_TRUE(o.accept(500000));
  // A restarted Motive: 0, 1, 2, ... with a dropped frame; the run's last frame is accepted.
  int f = 0;
  for (int i = 1; i < FrameOrder::kRestartRun; ++i, f += (i == 7 ? 2 : 1))
    EXPECT_FALSE(o.accept(f)) << i;
  EXPECT_TRUE(o.accept(f));
  EXPECT_EQ(o.restarts(), 1u);
  EXPECT_TRUE(o.accept(f + 1));
  EXPECT_FALSE(o.accept(f + 1));  // and the new count is ordered as before
}

TEST(FrameOrder, AStepBackWithinTheGapIsNeverARestart) {
  FrameOrder o;
  EXPECT_TRUE(o.accept(FrameOrder::kRestartGap));
  // Motive restarted 10 s after it started: the new count is refused until it passes the old one.
  for (int f = 0; f < FrameOrder::kRestartGap; ++f) ASSERT_FALSE(o.accept(f)) << f;
  EXPECT_TRUE(o.accept(FrameOrder::kRestartGap + 1));
  EXPECT_EQ(o.restarts(), 0u);
}

// A restarted Motive may have other assets and another frame layout than the handshake agreed:
// its frames are refused until a new client has done the handshake again, which then streams.
// Before, they were refused until prefpush restarted.
TEST(NatNetLoopback, ARestartedMotiveIsSeenAndANewHandshakeStreamsItsPose) {
  FakeNatNetServer server({});
  server.set_next_frame_number(2'000'000);  // Motive has run for hours
  NatNetClient client(client_for(server));
  client.start();
  ASSERT_TRUE(eventually([&] { return client.frames() >= 3; }));
  ASSERT_GE(client.latest()->frame, 2'000'000);
  EXPECT_FALSE(client.server_restarted());
  server.set_next_frame_number(0);  // restarted
  ASSERT_TRUE(eventually([&] { return client.server_restarted(); }));
  const auto stale = client.latest()->received;
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(client.latest()->received, stale);  // refused until a new handshake
  EXPECT_GE(client.latest()->frame, 2'000'000);
  client.stop();
  NatNetClient again(client_for(server));
  again.start();
  ASSERT_TRUE(eventually([&] { return again.frames() >= 3; }));
  EXPECT_LT(again.latest()->frame, 2'000'000);
  EXPECT_FALSE(again.server_restarted());
}

// A Motive restarted in unicast streams to its new clients only: the old one hears nothing, and
// after silence_for_handshake asks for a new handshake (RobotBackend::connect before a push).
TEST(NatNetLoopback, ASilentServerAsksForANewHandshake) {
  FakeNatNetServer server({});
  NatNetClientConfig config = client_for(server);
  config.silence_for_handshake = 300ms;
  NatNetClient client(config);
  client.start();
  ASSERT_TRUE(eventually([&] { return client.frames() >= 3; }));
  EXPECT_FALSE(client.needs_handshake());
  server.restart();  // forgets its unicast client
  ASSERT_TRUE(eventually([&] { return client.needs_handshake(); }));
  EXPECT_FALSE(client.server_restarted());  // no frame came to tell
}
