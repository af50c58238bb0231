#pragma once
// KUKA RSI Ethernet XML (shared/design/hw-protocols.md §2.1) as pure functions: the robot's <Rob>
// datagram in, the PC's <Sen> answer out (and the reverse pair for the fake robot). Parsing uses
// pugixml; attribute order, TYPE/Type spelling and extra elements are tolerated. Output uses
// fixed decimals.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace prefpush::hw::robot::rsi {

struct RsiError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Cartesian pose or correction: X, Y, Z in mm; A, B, C in degrees (A about Z, B about Y, C about
// X).
struct Frame6 {
  double x = 0, y = 0, z = 0, a = 0, b = 0, c = 0;
  friend bool operator==(const Frame6&, const Frame6&) = default;
};

struct RobMessage {
  std::uint64_t ipoc = 0;
  std::optional<Frame6> actual;    // <RIst>
  std::optional<Frame6> setpoint;  // <RSol>
  std::optional<long> delay;       // <Delay D=".."/>: late packages counted by the robot
};

struct SenMessage {
  std::string type = "ImFree";  // must equal SENTYPE on the controller
  Frame6 correction;            // <RKorr>
  bool stop = false;            // <Stop>1</Stop> wired to an RSI STOP object (ExitMoveCorr)
  std::uint64_t ipoc = 0;       // echo of the last received IPOC
};

// Throws RsiError naming what is wrong (not XML, root not Rob, no/bad IPOC, non-finite or
// missing RIst attribute, ...).
RobMessage parse_rob(std::string_view xml);
// Throws std::invalid_argument for a type that is not [A-Za-z0-9_]+ or a non-finite correction.
std::string write_sen(const SenMessage& msg);

// Fake robot side.
std::string write_rob(const RobMessage& msg);
SenMessage parse_sen(std::string_view xml);

}  // namespace prefpush::hw::robot::rsi
