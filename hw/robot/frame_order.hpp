#pragma once
// Which mocap frames refresh the pose, by frame number (hw-protocols.md §3: "frame number not
// increasing → hold"). A number not above the last accepted one is a duplicate, a reordered or
// replayed datagram or a frozen server: refused, so the sample ages and the safety monitor sees
// it as stale. A restarted Motive counts from 0 again. Numbers more than kRestartGap below the
// last that then count up for kRestartRun frames in a row are taken as a new run of the server
// (a stray old datagram is not a restart, half a second of a counting stream is): accept()
// answers true for the last of them and restarts() counts it. What to do with the new run is the
// client's (natnet_client.hpp: a new handshake first).
#include <cstdint>
#include <optional>

namespace prefpush::hw::robot {

class FrameOrder {
 public:
  static constexpr std::int64_t kRestartGap = 1200;  // 10 s of frames at 120 Hz
  static constexpr int kRestartRun = 60;             // 0.5 s of frames at 120 Hz

  // True when the frame is new and refreshes the pose.
  bool accept(std::int32_t frame);
  std::uint64_t restarts() const { return restarts_; }

 private:
  std::optional<std::int64_t> last_;
  std::optional<std::int64_t> run_last_;  // the newest frame of a run far below last_
  int run_ = 0;
  std::uint64_t restarts_ = 0;
};

}  // namespace prefpush::hw::robot
