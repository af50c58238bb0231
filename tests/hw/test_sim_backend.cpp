// SimBackend: the simulator behind the Backend interface.
#include <gtest/gtest.h>

#include <limits>

#include <memory>
#include <stdexcept>
#include <string>

#include "backend/sim_backend.hpp"
#include "pusher/simulate.hpp"

namespace prefpush::hw {
namespace {

const Tau kGood{1.0, 3.45, 0.14, 2.0};

TEST(SimBackend, IsNamedSim) {
  const std::unique_ptr<Backend> b = std::make_unique<SimBackend>();
  EXPECT_EQ(b->name(), "sim");
}

TEST(SimBackend, RunIsSimulateEpisode) {
  SimBackend b;
  const Episode a = b.run(kGood, 5);
  const Episode e = simulate_episode(kGood, PusherParams{}, 5);
  ASSERT_EQ(a.steps, e.steps);
  EXPECT_EQ(a.cost.j3, e.cost.j3);
  EXPECT_EQ(a.trajectory.back().x, e.trajectory.back().x);
}

TEST(SimBackend, NoiselessFlagSwitchesNoiseOff) {
  SimBackend b(PusherParams{}, true);
  EXPECT_FALSE(b.params().noise_enabled);
  const Episode a = b.run(kGood, 1), c = b.run(kGood, 2);
  EXPECT_EQ(a.steps, 60);
  EXPECT_EQ(a.trajectory.back().x, c.trajectory.back().x);
}

TEST(SimBackend, RefusesTauOutsideTheBox) {
  SimBackend b;
  EXPECT_NO_THROW(b.run({4, 1, 2, 0.1}, 0));
  try {
    b.run({1.0, 3.45, 0.14, 2.5}, 0);
    ADD_FAILURE() << "tau_d = 2.5 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tau_d"), std::string::npos) << e.what();
  }
  EXPECT_THROW(b.run({0.5, 3.45, 0.14, 2.0}, 0), std::invalid_argument);
  EXPECT_THROW(b.run({1.0, 3.45, std::numeric_limits<double>::quiet_NaN(), 2.0}, 0),
               std::invalid_argument);
}

TEST(SimBackend, ChecksItsParameters) {
  PusherParams p;
  p.substeps = 0;
  EXPECT_THROW(SimBackend{p}, std::invalid_argument);
}

}  // namespace
}  // namespace prefpush::hw
