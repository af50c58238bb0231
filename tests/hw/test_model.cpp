// Quasi-static model, pusher-slider.md §2 and the invariants §7.1-§7.6.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pusher/model.hpp"

namespace prefpush::hw {
namespace {

PusherModel default_model() {
  return PusherModel(PusherParams{});
}

PusherModel model_with_mu(double mu, double pusher_radius = 1.0) {
  PusherParams p;
  p.mu_p = mu;
  p.pusher_radius_cm = pusher_radius;
  return PusherModel(p);
}

// §7.6: c/a by midpoint quadrature of (1/A) * integral |r| dA over the unit square.
TEST(SquareLimitSurface, COverAMatchesQuadrature) {
  const int n = 1000;  // per half-axis, one quadrant (the integrand is symmetric)
  const double h = 0.5 / n;
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) sum += std::hypot((i + 0.5) * h, (j + 0.5) * h);
  const double quadrature = 4 * sum * h * h;  // area of the unit square is 1
  EXPECT_NEAR(quadrature, 0.3825979, 1e-6);
  EXPECT_NEAR(square_c_over_a(), quadrature, 1e-6);
  EXPECT_NEAR(square_c_over_a(), 0.3825979, 1e-7);
}

// §7.1: d = 0 and u = (v, 0) push straight along psi.
TEST(FrictionlessModel, StraightPushMovesAlongThePushDirection) {
  const PusherModel m = default_model();
  const double v = 7.5;
  const PusherState r0 = m.rate({1, 2, 0, 0}, {v, 0});
  EXPECT_NEAR(r0.x, 0, 1e-15);  // theta = 0, theta_off = pi/2: the motion is (0, v)
  EXPECT_DOUBLE_EQ(r0.y, v);
  EXPECT_EQ(r0.theta, 0);
  EXPECT_EQ(r0.d, 0);
  const double theta = -0.8;
  const PusherState r = m.rate({0, 0, theta, 0}, {v, 0});
  EXPECT_NEAR(r.x, v * std::cos(theta + std::numbers::pi / 2), 1e-14);
  EXPECT_NEAR(r.y, v * std::sin(theta + std::numbers::pi / 2), 1e-14);
  EXPECT_EQ(r.theta, 0);
  EXPECT_EQ(r.d, 0);
}

// §7.2: offset push with the spec's numbers, and mirror symmetry.
TEST(FrictionlessModel, OffsetPushMatchesTheSpecNumbers) {
  const PusherModel m = default_model();
  const BodyMotion b = m.body_motion(2.0, {5.0, 0.0});
  EXPECT_EQ(b.vy, 0);  // the CoM moves along the normal
  EXPECT_NEAR(b.omega, -0.6306, 5e-5);
  EXPECT_NEAR(b.d_rate, -3.4685, 5e-5);
  EXPECT_NEAR(std::hypot(b.vx, b.vy), 3.7387, 5e-5);
  EXPECT_EQ(b.mode, ContactMode::frictionless);

  const BodyMotion p = m.body_motion(1.3, {4.0, 2.5});
  const BodyMotion q = m.body_motion(-1.3, {4.0, -2.5});
  EXPECT_DOUBLE_EQ(q.omega, -p.omega);
  EXPECT_DOUBLE_EQ(q.d_rate, -p.d_rate);
  EXPECT_DOUBLE_EQ(q.vx, p.vx);
}

// §7.3: the contact point of the slider moves with the pusher along the normal, in every mode.
TEST(Model, NonPenetrationInEveryMode) {
  for (double mu : {0.0, 0.3, 0.8}) {
    const PusherModel m = model_with_mu(mu);
    for (double d : {-4.0, -1.5, 0.0, 0.7, 3.6})
      for (double uy : {-20.0, -3.0, 0.0, 1.0, 15.0}) {
        const PusherInput u{6.0, uy};
        const BodyMotion b = m.body_motion(d, u);
        EXPECT_NEAR(b.vx - b.omega * d, u.ux, 1e-12) << "mu=" << mu << " d=" << d << " uy=" << uy;
      }
  }
}

// §7.4: the twist is along the limit-surface normal L*w for w = J_c^T (f_n, 0), with positive
// factor, and the power equals f_n u_x.
TEST(FrictionlessModel, TwistIsTheLimitSurfaceNormalOfANormalForce) {
  const PusherModel m = default_model();
  const double c2 = m.c_sq(), fn = 2.0;
  for (double d : {-3.0, -0.4, 0.0, 1.1, 4.2}) {
    const PusherInput u{8.0, -1.0};
    const BodyMotion b = m.body_motion(d, u);
    const double w[3] = {fn, 0, -d * fn};
    const double lw[3] = {w[0], w[1], w[2] / c2};
    const double k = b.vx / lw[0];
    EXPECT_GT(k, 0);
    EXPECT_NEAR(b.vy, k * lw[1], 1e-12);
    EXPECT_NEAR(b.omega, k * lw[2], 1e-12);
    const double power = w[0] * b.vx + w[1] * b.vy + w[2] * b.omega;
    EXPECT_GT(power, 0);
    EXPECT_NEAR(power, fn * u.ux, 1e-12);
  }
}

TEST(Model, PullingExertsNoForce) {
  for (double mu : {0.0, 0.3}) {
    const PusherModel m = model_with_mu(mu);
    for (double ux : {0.0, -2.0}) {
      const BodyMotion b = m.body_motion(1.0, {ux, 3.0});
      EXPECT_EQ(b.mode, ContactMode::no_force);
      EXPECT_EQ(b.vx, 0);
      EXPECT_EQ(b.vy, 0);
      EXPECT_EQ(b.omega, 0);
      EXPECT_EQ(b.d_rate, 3.0);
    }
  }
}

// §7.5: inside the cone the pusher only rolls along the face.
TEST(FrictionalModel, StickingContactOnlyRollsByThePusherRadius) {
  for (double rp : {0.0, 1.0}) {
    const PusherModel m = model_with_mu(0.3, rp);
    for (double d : {-2.0, 0.0, 1.5}) {
      const MotionCone cone = m.motion_cone(d);
      ASSERT_LT(cone.gamma_b, cone.gamma_t);
      const double ratio = 0.5 * (cone.gamma_b + cone.gamma_t);
      const BodyMotion b = m.body_motion(d, {5.0, 5.0 * ratio});
      EXPECT_EQ(b.mode, ContactMode::sticking);
      EXPECT_NEAR(b.d_rate, rp * b.omega, 1e-12);
      if (rp == 0.0) {
        EXPECT_EQ(b.d_rate, 0.0);
      }
    }
  }
}

TEST(FrictionalModel, ModeFollowsTheRatioAgainstTheCone) {
  const PusherModel m = model_with_mu(0.3);
  const double d = 0.8;
  const MotionCone cone = m.motion_cone(d);
  EXPECT_EQ(m.body_motion(d, {2.0, 2.0 * (cone.gamma_t + 0.1)}).mode, ContactMode::sliding_up);
  EXPECT_EQ(m.body_motion(d, {2.0, 2.0 * (cone.gamma_b - 0.1)}).mode, ContactMode::sliding_down);
  EXPECT_EQ(m.body_motion(d, {2.0, 2.0 * cone.gamma_t}).mode, ContactMode::sticking);
}

// §7.5: the forces at the cone edges lie on the friction cone. With L = diag(1, 1, 1/c^2) the
// force is (v_x, v_y) itself, and omega must equal the moment of that force over c^2.
TEST(FrictionalModel, EdgeForcesLieOnTheFrictionCone) {
  const double mu = 0.3;
  const PusherModel m = model_with_mu(mu);
  const double px = -4.5;
  for (double d : {-3.0, 0.0, 2.0}) {
    const BodyMotion up = m.body_motion(d, {4.0, 40.0});
    const BodyMotion down = m.body_motion(d, {4.0, -40.0});
    ASSERT_EQ(up.mode, ContactMode::sliding_up);
    ASSERT_EQ(down.mode, ContactMode::sliding_down);
    EXPECT_NEAR(up.vy / up.vx, mu, 1e-12);
    EXPECT_NEAR(down.vy / down.vx, -mu, 1e-12);
    for (const BodyMotion& b : {up, down, m.body_motion(d, {4.0, 0.1})})
      EXPECT_NEAR(b.omega, (-d * b.vx + px * b.vy) / m.c_sq(), 1e-12);
  }
}

// §7.5: left and right limits agree at gamma_b and gamma_t.
TEST(FrictionalModel, ModesJoinContinuouslyAtTheConeEdges) {
  const PusherModel m = model_with_mu(0.3);
  const double ux = 5.0, eps = 1e-9;
  for (double d : {-2.5, 0.3, 3.0}) {
    const MotionCone cone = m.motion_cone(d);
    for (double gamma : {cone.gamma_t, cone.gamma_b}) {
      const BodyMotion a = m.body_motion(d, {ux, ux * gamma * (1 - eps)});
      const BodyMotion b = m.body_motion(d, {ux, ux * gamma * (1 + eps)});
      EXPECT_NE(a.mode, b.mode);
      EXPECT_NEAR(a.vx, b.vx, 1e-7);
      EXPECT_NEAR(a.vy, b.vy, 1e-7);
      EXPECT_NEAR(a.omega, b.omega, 1e-7);
      EXPECT_NEAR(a.d_rate, b.d_rate, 1e-7);
    }
  }
}

// §7.5: for mu_p -> 0 the hybrid model reduces to the frictionless one.
TEST(FrictionalModel, ReducesToTheFrictionlessModelAsMuVanishes) {
  const PusherModel frictionless = default_model();
  const PusherModel tiny = model_with_mu(1e-12);
  for (double d : {-3.5, -1.0, 0.0, 2.2})
    for (double uy : {-10.0, 0.0, 4.0}) {
      const PusherInput u{7.0, uy};
      const BodyMotion a = frictionless.body_motion(d, u);
      const BodyMotion b = tiny.body_motion(d, u);
      const BodyMotion c = frictionless.frictional_body_motion(d, u);  // mu_p = 0 exactly
      for (const BodyMotion& x : {b, c}) {
        EXPECT_NEAR(x.vx, a.vx, 1e-10);
        EXPECT_NEAR(x.vy, a.vy, 1e-10);
        EXPECT_NEAR(x.omega, a.omega, 1e-10);
        EXPECT_NEAR(x.d_rate, a.d_rate, 1e-10);
      }
    }
}

// With d held fixed (u_y cancels the self-centring) the slider runs on a circle of curvature
// -d/c^2: compare one held period against the closed form.
TEST(Model, StepFollowsTheExactArcAtConstantOffset) {
  const PusherModel m = default_model();
  const double d = 1.7, ux = 9.0;
  const double dd = m.c_sq() + d * d;
  const PusherInput u{ux, m.lever() * d * ux / dd};
  const PusherState x0{3.0, -4.0, 0.4, d};
  const PusherState x1 = m.step(x0, u);
  const double v = m.c_sq() * ux / dd, omega = -d * ux / dd, dt = 0.1;
  const double psi0 = x0.theta + std::numbers::pi / 2, psi1 = psi0 + omega * dt;
  EXPECT_NEAR(x1.d, d, 1e-14);
  EXPECT_NEAR(x1.theta, x0.theta + omega * dt, 1e-14);
  EXPECT_NEAR(x1.x, x0.x + v / omega * (std::sin(psi1) - std::sin(psi0)), 1e-11);
  EXPECT_NEAR(x1.y, x0.y - v / omega * (std::cos(psi1) - std::cos(psi0)), 1e-11);
}

// §2.5: ten RK4 sub-steps are converged.
TEST(Model, TenSubstepsAreConverged) {
  for (double mu : {0.0, 0.3}) {
    PusherParams p, pf;
    pf.substeps = 1000;
    p.mu_p = pf.mu_p = mu;
    const PusherModel a(p), b(pf);
    const PusherState x0{1.0, 2.0, -0.3, -1.2};
    const PusherInput u{18.0, -12.0};
    const PusherState xa = a.step(x0, u), xb = b.step(x0, u);
    EXPECT_NEAR(xa.x, xb.x, 1e-7);
    EXPECT_NEAR(xa.y, xb.y, 1e-7);
    EXPECT_NEAR(xa.theta, xb.theta, 1e-7);
    EXPECT_NEAR(xa.d, xb.d, 1e-6);
    EXPECT_NE(xa.x, x0.x);
  }
}

}  // namespace
}  // namespace prefpush::hw
