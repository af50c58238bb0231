// The frozen learned cost (issue 12, item 3): it ranks the points of a known cost from duels, it
// is the EP posterior mean with the sign turned, and its JSON round trip is exact.
#include <gtest/gtest.h>

#include <cmath>

#include "model/ep.hpp"
#include "model/laplace.hpp"
#include "model/learned_cost.hpp"
#include "model/preference_data.hpp"
#include "rng.hpp"
#include "serialise/learned_cost_json.hpp"

using namespace prefpush;
using namespace prefpush::engine;

namespace {
Space box2() {
  return Space{{{"x", 0, 4, ""}, {"y", -1, 1, ""}}};
}
double truth(const Eigen::VectorXd& x) {
  return (x[0] - 1) * (x[0] - 1) + 2 * x[1] * x[1];
}

std::vector<Comparison> duels(int n, std::uint64_t seed, bool with_ties) {
  Rng rng(seed);
  std::vector<Comparison> out;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd a(2), b(2);
    a << rng.uniform(0, 4), rng.uniform(-1, 1);
    b << rng.uniform(0, 4), rng.uniform(-1, 1);
    const double ca = truth(a), cb = truth(b);
    Outcome o = ca < cb ? Outcome::a_better : Outcome::b_better;
    if (with_ties && std::abs(ca - cb) < 0.2) o = Outcome::tie;
    out.push_back({a, b, o});
  }
  return out;
}
}  // namespace

TEST(LearnedCost, RanksTheTrueCostOnFreshPoints) {
  const LearnedCost c = fit_learned_cost(box2(), duels(60, 1, true));
  Rng rng(99);
  int agree = 0, total = 0;
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd a(2), b(2);
    a << rng.uniform(0, 4), rng.uniform(-1, 1);
    b << rng.uniform(0, 4), rng.uniform(-1, 1);
    if (std::abs(truth(a) - truth(b)) < 0.5) continue;
    ++total;
    agree += (c.cost(a) < c.cost(b)) == (truth(a) < truth(b));
  }
  EXPECT_GT(static_cast<double>(agree) / total, 0.85);
}

TEST(LearnedCost, PredictAgreesWithCostAndHasStd) {
  const LearnedCost c = fit_learned_cost(box2(), duels(20, 2, false));
  Eigen::MatrixXd X(3, 2);
  X << 1, 0, 3.5, 0.9, 0.2, -0.5;
  const Prediction p = c.predict(X);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(p.mean[i], c.cost(X.row(i).transpose()));
    EXPECT_GT(p.std[i], 0.0);
  }
}

TEST(LearnedCost, IsTheEpPosteriorMeanWithTheSignTurned) {
  const LearnedCost c = fit_learned_cost(box2(), duels(30, 3, true));
  ASSERT_TRUE(c.converged());
  const PreferenceData data = make_preference_data(c.comparisons(), c.space());
  const EpFit ep = fit_ep(data, c.kernel(), c.threshold());
  const LaplaceFit laplace = fit_laplace(data, c.kernel(), c.threshold());
  double largest_laplace_gap = 0;
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(1, 0), Eigen::Vector2d(3.5, 0.9)}) {
    const Eigen::VectorXd u = c.space().to_unit(x);
    EXPECT_DOUBLE_EQ(c.cost(x), -ep.posterior.mean(u));
    largest_laplace_gap =
        std::max(largest_laplace_gap, std::abs(c.cost(x) + laplace.posterior.mean(u)));
  }
  EXPECT_GT(largest_laplace_gap, 1e-3);  // the check tells the two posteriors apart
}

TEST(LearnedCost, JsonRoundTripGivesTheSameCosts) {
  const LearnedCost c = fit_learned_cost(box2(), duels(25, 3, true));
  const LearnedCost r = learned_cost_from_json(nlohmann::json::parse(to_json(c).dump()));
  Rng rng(5);
  for (int k = 0; k < 20; ++k) {
    Eigen::VectorXd x(2);
    x << rng.uniform(0, 4), rng.uniform(-1, 1);
    EXPECT_EQ(c.cost(x), r.cost(x));
  }
}

TEST(LearnedCost, EdgeCases) {
  EXPECT_THROW(fit_learned_cost(box2(), {}), std::invalid_argument);
  // One vote, and only ties: finite costs, no crash.
  auto one = duels(1, 4, false);
  EXPECT_TRUE(std::isfinite(fit_learned_cost(box2(), one).cost(one[0].a)));
  auto ties = duels(5, 5, false);
  for (auto& t : ties) t.outcome = Outcome::tie;
  const LearnedCost tc = fit_learned_cost(box2(), ties);
  EXPECT_TRUE(std::isfinite(tc.cost(ties[0].a)));
  EXPECT_GT(tc.threshold(), 0.0);
}

TEST(LearnedCost, MalformedJsonIsRefusedWithTheField) {
  const nlohmann::json good = to_json(fit_learned_cost(box2(), duels(5, 6, false)));
  auto expect_field = [](nlohmann::json j, const std::string& field) {
    try {
      learned_cost_from_json(j);
      FAIL() << "accepted: " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  auto j = good;
  j["format"] = "other";
  expect_field(j, "format");
  j = good;
  j["kernel"]["lengthscales"] = {1.0};
  expect_field(j, "kernel.lengthscales");
  j = good;
  j["kernel"]["outputscale"] = -1;
  expect_field(j, "kernel.outputscale");
  j = good;
  j["comparisons"] = nlohmann::json::array();
  expect_field(j, "comparisons");
  j = good;
  j["comparisons"][0]["a"] = {1e308 * 10, 0.0};
  expect_field(j, "comparisons.a");
  // Accepted before (a CLI review): values no fit gives, which made the cost 0 everywhere.
  for (const double l : {1e-300, 1e300}) {
    j = good;
    j["kernel"]["lengthscales"] = {l, 1.0};
    expect_field(j, "kernel.lengthscales");
  }
  j = good;
  j["kernel"]["outputscale"] = 1e300;
  expect_field(j, "kernel.outputscale");
  j = good;
  j["tie_threshold"] = 1e300;
  expect_field(j, "tie_threshold");
  j = good;
  j["comparisons"][0]["a"] = {1e6, 0.0};
  expect_field(j, "a point outside the space");
  // Accepted and ignored before (a CLI review): a scale the file is not in, and unknown keys.
  for (const nlohmann::json& scale : {nlohmann::json("cost"), nlohmann::json(3)}) {
    j = good;
    j["scale"] = scale;
    expect_field(j, "scale");
  }
  j = good;
  j["comment"] = "x";
  expect_field(j, "unknown field 'comment'");
  j = good;
  j["kernel"]["variance"] = 1;
  expect_field(j, "kernel: unknown field 'variance'");
  j = good;
  j["comparisons"][0]["weight"] = 2;
  expect_field(j, "comparisons: unknown field 'weight'");
  j = good;
  j.erase("scale");  // the one optional key
  EXPECT_NO_THROW(learned_cost_from_json(j));
}

// A fit asked to stop ends at that evaluation of the evidence, not at the end of the fit (one fit
// takes minutes on a few hundred duels, for a page already closed); a stop never asked for
// changes nothing.
TEST(LearnedCost, AFitAskedToStopEndsAtOnceAndAStopNotAskedChangesNothing) {
  const auto comps = duels(40, 5, false);
  int asked = 0;
  LearnedCostOptions o;
  o.stop = [&] { return ++asked == 3; };
  EXPECT_THROW(fit_learned_cost(box2(), comps, o), Stopped);
  EXPECT_EQ(asked, 3);  // asked at each evaluation, and none after the stop

  asked = 0;
  o.stop = [&] { return ++asked < 0; };
  const LearnedCost watched = fit_learned_cost(box2(), comps, o);
  const LearnedCost plain = fit_learned_cost(box2(), comps);
  EXPECT_GT(asked, 20);  // each evaluation of every start, and each EP fit of the outputscale grid
  EXPECT_EQ(watched.kernel().lengthscales, plain.kernel().lengthscales);
  EXPECT_EQ(watched.kernel().outputscale, plain.kernel().outputscale);
}
