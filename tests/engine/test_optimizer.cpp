#include <gtest/gtest.h>

#include <cmath>

#include "optimise/maximise.hpp"
#include "optimizer.hpp"
#include "serialise/optimizer_json.hpp"
#include "testfunc/test_functions.hpp"

namespace prefpush::engine {
namespace {

// Drives an optimiser on a test function with the exact oracle for `duels` duels.
void drive(Optimizer& opt, const TestFunction& f, int duels) {
  for (int k = 0; k < duels; ++k) {
    const Duel d = opt.next_duel();
    opt.tell(d.a, d.b, f.f(d.a) <= f.f(d.b) ? Outcome::a_better : Outcome::b_better);
    if (uses_costs(opt.method())) opt.tell_cost(d.a, f.f(d.a)), opt.tell_cost(d.b, f.f(d.b));
  }
}

class EveryMethod : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryMethod, JsonRoundTripProposesTheSameNextDuel) {
  const TestFunction& f = test_function("branin");
  MethodOptions o;
  o.initial_random_duels = 3;
  Optimizer opt(f.space, GetParam(), o, 17);
  drive(opt, f, 6);
  const std::string text = to_json(opt.state()).dump();
  Optimizer copy(state_from_json(nlohmann::json::parse(text)));
  EXPECT_EQ(to_json(copy.state()).dump(), text);
  const Duel a = opt.next_duel(), b = copy.next_duel();
  EXPECT_EQ(a.a, b.a);
  EXPECT_EQ(a.b, b.b);
}

TEST_P(EveryMethod, SameSeedSameDuelsAndProposalsInsideTheBox) {
  const TestFunction& f = test_function("hartmann3");
  MethodOptions o;
  o.initial_random_duels = 2;
  Optimizer x(f.space, GetParam(), o, 3), y(f.space, GetParam(), o, 3);
  drive(x, f, 5);
  drive(y, f, 5);
  const Duel a = x.next_duel(), b = y.next_duel();
  EXPECT_EQ(a.a, b.a);
  EXPECT_EQ(a.b, b.b);
  EXPECT_NO_THROW(f.space.check_point(a.a, "a"));
  EXPECT_NO_THROW(f.space.check_point(a.b, "b"));
  EXPECT_GT((a.a - a.b).cwiseAbs().maxCoeff(), 0.0);
}

TEST_P(EveryMethod, PoolModeProposesPoolPoints) {
  const TestFunction& f = test_function("branin");
  MethodOptions o;
  o.initial_random_duels = 2;
  Optimizer opt(f.space, GetParam(), o, 4);
  drive(opt, f, 4);
  std::vector<Eigen::VectorXd> pool;
  for (const auto& c : opt.state().comparisons) pool.push_back(c.a), pool.push_back(c.b);
  const Duel d = opt.next_duel(pool);
  EXPECT_TRUE(d.a_is_known && d.b_is_known);
  auto in_pool = [&](const Eigen::VectorXd& x) {
    for (const auto& p : pool)
      if (p == x) return true;
    return false;
  };
  EXPECT_TRUE(in_pool(d.a));
  EXPECT_TRUE(in_pool(d.b));
}

TEST_P(EveryMethod, ProposesWithoutAnyDataOrInitialDuels) {
  // init_duels 0 is valid: the method's own rule must cope with no votes at all (bo-ei, which
  // models costs, says clearly that it has none).
  const TestFunction& f = test_function("branin");
  Optimizer opt(f.space, GetParam(), {}, 2);
  if (uses_costs(GetParam())) {
    EXPECT_THROW(opt.next_duel(), std::logic_error);
    return;
  }
  drive(opt, f, 3);
  EXPECT_EQ(opt.state().comparisons.size(), 3u);
  const Duel d = opt.next_duel();
  EXPECT_NO_THROW(f.space.check_point(d.a, "a"));
  EXPECT_NO_THROW(f.space.check_point(d.b, "b"));
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryMethod, ::testing::ValuesIn(method_names()),
                         [](const auto& info) {
                           std::string n = info.param;
                           for (auto& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

TEST(OptimizerInput, BadInputRaisesClearErrors) {
  Space s;
  s.params = {{"a", 0, 1, ""}, {"b", 0, 1, ""}};
  EXPECT_THROW(Optimizer(s, "no-such-method", {}, 0), std::invalid_argument);
  Space bad = s;
  bad.params[1].low = 2;
  EXPECT_THROW(Optimizer(bad, "eubo", {}, 0), std::invalid_argument);
  Space nan = s;
  nan.params[0].high = std::nan("");
  EXPECT_THROW(Optimizer(nan, "eubo", {}, 0), std::invalid_argument);
  Optimizer opt(s, "eubo", {}, 0);
  EXPECT_THROW(opt.tell(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector2d(0.1, 0.2), Outcome::tie),
               std::invalid_argument);
  EXPECT_THROW(
      opt.tell(Eigen::Vector2d(std::nan(""), 0.2), Eigen::Vector2d(0.1, 0.2), Outcome::tie),
      std::invalid_argument);
  EXPECT_THROW(opt.tell(Eigen::Vector2d(1.5, 0.2), Eigen::Vector2d(0.1, 0.2), Outcome::tie),
               std::invalid_argument);
  EXPECT_THROW(opt.predict(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  MethodOptions o;
  o.tie_threshold = -1;
  EXPECT_THROW(Optimizer(s, "eubo", o, 0), std::invalid_argument);
  try {
    Optimizer(s, "no-such-method", {}, 0);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-method"), std::string::npos);
  }
  EXPECT_THROW(options_from_json(nlohmann::json{{"no_such_option", 1}}), std::invalid_argument);
}

// An integer option beyond the range of int is refused: read as int it wrapped modulo 2^32
// (4294967298 initial duels became 2, 4294967297 samples became 1), and the refusal of an integer
// option prints it as one.
TEST(OptimizerOptions, IntegersBeyondTheRangeOfIntAreRefusedNotWrapped) {
  for (const char* key : {"initial_random_duels", "mcmc_samples", "restarts", "refit_every"})
    for (const nlohmann::json& v :
         {nlohmann::json(4294967298LL), nlohmann::json(4294967297ULL),
          nlohmann::json(-4294967295LL), nlohmann::json(std::uint64_t{1} << 63)}) {
      try {
        options_from_json(nlohmann::json{{key, v}});
        ADD_FAILURE() << key << " = " << v.dump() << " was accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
      }
    }
  try {
    options_from_json(nlohmann::json{{"refit_every", 0}});
    ADD_FAILURE() << "refit_every = 0 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("refit_every = 0:"), std::string::npos) << e.what();
  }
  EXPECT_EQ(options_from_json(nlohmann::json{{"mcmc_samples", 2000}}).mcmc_samples, 2000);
}

// The default schedule the README states: a refit at every new comparison through 100 of them,
// then at every tenth since the last fit.
TEST(OptimizerOptions, HyperparametersAreRefittedAtEveryVoteThroughAHundredThenEveryTen) {
  const MethodOptions o;
  EXPECT_TRUE(o.refit_due(0, -1));
  for (int n = 1; n <= 100; ++n) {
    EXPECT_TRUE(o.refit_due(n, n - 1)) << n;
    EXPECT_FALSE(o.refit_due(n, n)) << n;
  }
  for (int n = 101; n < 110; ++n) EXPECT_FALSE(o.refit_due(n, 100)) << n;
  EXPECT_TRUE(o.refit_due(110, 100));
}

TEST(AcquisitionOptimiser, ReachesAMaximumOnTheBoundExactlyAndAnInteriorOneNearIt) {
  Rng rng(1);
  // Maximum outside the box: the optimum is the face x0 = 1.
  const AcquisitionFn outside = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g) *g = Eigen::Vector2d(-2 * (x[0] - 1.3), -2 * (x[1] - 0.4));
    return -std::pow(x[0] - 1.3, 2) - std::pow(x[1] - 0.4, 2);
  };
  const MaximiseResult r = maximise_on_box(outside, 2, {}, {}, rng);
  EXPECT_EQ(r.x[0], 1.0);
  EXPECT_NEAR(r.x[1], 0.4, 1e-6);
  // Interior maximum 0.02 from a face: not pulled onto it.
  const AcquisitionFn inside = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    if (g) *g = Eigen::Vector2d(-2 * (x[0] - 0.98), -2 * (x[1] - 0.02));
    return -std::pow(x[0] - 0.98, 2) - std::pow(x[1] - 0.02, 2);
  };
  const MaximiseResult q = maximise_on_box(inside, 2, {}, {}, rng);
  EXPECT_NEAR(q.x[0], 0.98, 1e-6);
  EXPECT_NEAR(q.x[1], 0.02, 1e-6);
}

TEST(AcquisitionOptimiser, MustStartIsAlwaysUsed) {
  Rng rng(2);
  // A narrow peak that quasi-random samples miss: found only from the must-start next to it.
  const AcquisitionFn peak = [](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    const double r2 = (x - Eigen::Vector2d(0.123, 0.877)).squaredNorm();
    const double v = std::exp(-r2 / 1e-6);
    if (g) *g = -2 * v / 1e-6 * (x - Eigen::Vector2d(0.123, 0.877));
    return v;
  };
  MaximiseOptions o;
  o.raw_samples = 64;
  const MaximiseResult r = maximise_on_box(peak, 2, {Eigen::Vector2d(0.1235, 0.8765)}, o, rng);
  EXPECT_GT(r.value, 0.99);
}

TEST(TestFunctions, KnownMinimaAtKnownMinimisers) {
  for (const auto& name : test_function_names()) {
    const TestFunction& f = test_function(name);
    for (const auto& x : f.minimisers) EXPECT_NEAR(f.f(x), f.minimum, 1e-5) << name;
    // No lower value on a coarse random scan of the domain.
    Rng rng(9);
    for (int i = 0; i < 20000; ++i) {
      Eigen::VectorXd x(f.space.dim());
      for (int j = 0; j < f.space.dim(); ++j)
        x[j] = rng.uniform(f.space.params[j].low, f.space.params[j].high);
      EXPECT_GE(f.f(x), f.minimum - 1e-9) << name;
    }
  }
}

}  // namespace
}  // namespace prefpush::engine
