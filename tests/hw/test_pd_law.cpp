// The critically damped loop update of every controller loop (pusher-slider.md §4, §7.7).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "pusher/pd_law.hpp"

namespace prefpush::hw {
namespace {

constexpr double kDt = 0.1;

using Update = LoopUpdate (*)(double, double, double, double);

// Closes the loop around an ideal integrator e_dot = commanded rate, held over each step.
struct IdealLoop {
  Update update;
  double tau, e = 1.0, r = 0.0;
  void step() {
    const LoopUpdate u = update(e, r, tau, kDt);
    e += kDt * u.command_rate;
    r = u.rate_state;
  }
};

TEST(PdEuler, IdealIntegratorDecayMatchesTheSpec) {
  IdealLoop loop{pd_euler, 1.0};
  for (int k = 0; k < 10; ++k) loop.step();
  EXPECT_NEAR(loop.e, 0.7043, 5e-5);  // continuous law: 0.7358
  for (int k = 10; k < 50; ++k) loop.step();
  EXPECT_NEAR(loop.e, 0.0442, 5e-5);  // continuous law: 0.0404
}

TEST(PdExact, ReproducesTheContinuousSolution) {
  for (double tau : {0.05, 0.14, 1.0, 3.45}) {
    IdealLoop loop{pd_exact, tau};
    for (int k = 1; k <= 100; ++k) {
      loop.step();
      const double t = k * kDt;
      EXPECT_NEAR(loop.e, (1 + t / tau) * std::exp(-t / tau), 1e-13) << "tau=" << tau << " k=" << k;
      EXPECT_NEAR(loop.r, -t / (tau * tau) * std::exp(-t / tau), 1e-12);
    }
  }
}

// Eigenvalues of the one-step map (e, r) -> (e', r') of the loop, built from the implementation.
std::array<std::complex<double>, 2> loop_eigenvalues(Update update, double tau) {
  IdealLoop a{update, tau, 1.0, 0.0}, b{update, tau, 0.0, 1.0};
  a.step();
  b.step();
  const double trace = a.e + b.r, det = a.e * b.r - b.e * a.r;
  const std::complex<double> root = std::sqrt(std::complex<double>(trace * trace / 4 - det));
  return {trace / 2 + root, trace / 2 - root};
}

double spectral_radius(Update update, double tau) {
  const auto ev = loop_eigenvalues(update, tau);
  return std::max(std::abs(ev[0]), std::abs(ev[1]));
}

TEST(PdEuler, StableExactlyAboveTheBound) {
  EXPECT_NEAR(pd_euler_tau_bound(kDt), 0.1207, 5e-5);
  EXPECT_GT(spectral_radius(pd_euler, 0.1), 1.0);
  EXPECT_GT(spectral_radius(pd_euler, 0.12), 1.0);
  for (double tau : {0.121, 0.14, 0.31, 1.0, 4.0}) EXPECT_LT(spectral_radius(pd_euler, tau), 1.0);
  EXPECT_NEAR(spectral_radius(pd_euler, pd_euler_tau_bound(kDt)), 1.0, 1e-12);

  const auto ev01 = loop_eigenvalues(pd_euler, 0.1);  // {0.618, -1.618}
  EXPECT_NEAR(ev01[0].real(), 0.618, 5e-4);
  EXPECT_NEAR(ev01[1].real(), -1.618, 5e-4);
  const auto ev014 = loop_eigenvalues(pd_euler, 0.14);  // {0.686, -0.625}
  EXPECT_NEAR(ev014[0].real(), 0.686, 5e-4);
  EXPECT_NEAR(ev014[1].real(), -0.625, 5e-4);

  // And in closed loop: tau = 0.1 diverges with alternating sign, tau = 0.14 decays.
  IdealLoop unstable{pd_euler, 0.1}, stable{pd_euler, 0.14};
  for (int k = 0; k < 40; ++k) unstable.step(), stable.step();
  EXPECT_GT(std::abs(unstable.e), 1e3);
  EXPECT_LT(std::abs(stable.e), 1e-3);
}

TEST(PdExact, StableForEveryTau) {
  for (double tau : {0.01, 0.1, 0.12, 1.0}) EXPECT_LT(spectral_radius(pd_exact, tau), 1.0);
}

TEST(PdEuler, BothOutputsAreTheEulerRate) {
  const LoopUpdate u = pd_euler(2.0, -0.5, 0.5, kDt);
  EXPECT_DOUBLE_EQ(u.command_rate, -0.5 + kDt * (-2.0 / 0.25 + 2 * 0.5 / 0.5));
  EXPECT_EQ(u.rate_state, u.command_rate);
}

}  // namespace
}  // namespace prefpush::hw
