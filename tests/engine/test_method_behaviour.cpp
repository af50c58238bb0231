// Behaviour of the initial design and of the choices where the engine departs from a reference
// implementation (README, "Regret against random"; each was seen to go wrong without it).
#include <gtest/gtest.h>

#include <algorithm>

#include "model/duel_space.hpp"
#include "model/ep.hpp"
#include "model/laplace.hpp"
#include "model/likelihood.hpp"
#include "model/preference_data.hpp"
#include "model/skew_posterior.hpp"
#include "model/tmvn_sampler.hpp"
#include "optimizer.hpp"
#include "rng.hpp"
#include "serialise/optimizer_json.hpp"
#include "testfunc/test_functions.hpp"

namespace prefpush::engine {
namespace {

Space unit_line() {
  Space s;
  s.params = {{"x", 0, 1, ""}};
  return s;
}

// Largest gap between neighbours of the points on the circle [0, 1) (the design is shifted mod 1).
double largest_circular_gap(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  double gap = 1.0 - x.back() + x.front();
  for (std::size_t i = 1; i < x.size(); ++i) gap = std::max(gap, x[i] - x[i - 1]);
  return gap;
}

// The 2K points of K initial duels, each voted for the lower x.
std::vector<double> initial_points(const std::string& design, int duels, std::uint64_t seed) {
  MethodOptions o;
  o.initial_random_duels = duels;
  o.initial_design = design;
  Optimizer opt(unit_line(), "random", o, seed);
  std::vector<double> x;
  for (int k = 0; k < duels; ++k) {
    const Duel d = opt.next_duel();
    if (!d.a_is_known) x.push_back(d.a[0]);
    if (!d.b_is_known) x.push_back(d.b[0]);
    opt.tell(d.a, d.b, d.a[0] < d.b[0] ? Outcome::a_better : Outcome::b_better);
  }
  return x;
}

TEST(InitialDesign, KnockoutPitsTheRunningWinnerAgainstANewPoint) {
  const TestFunction& f = test_function("branin");
  MethodOptions o;
  o.initial_random_duels = 5;
  ASSERT_EQ(o.initial_design, "knockout");  // the default
  Optimizer opt(f.space, "eubo", o, 7);
  std::vector<Eigen::VectorXd> seen;
  Eigen::VectorXd winner;
  for (int k = 0; k < 5; ++k) {
    const Duel d = opt.next_duel();
    if (k == 0) {
      EXPECT_FALSE(d.a_is_known || d.b_is_known);
      seen.push_back(d.a);
    } else {
      EXPECT_TRUE(d.a_is_known) << k;
      EXPECT_EQ(d.a, winner) << k;  // exactly, in the caller's units
    }
    EXPECT_FALSE(d.b_is_known) << k;
    for (const auto& p : seen) EXPECT_NE(p, d.b) << k;
    seen.push_back(d.b);
    const bool a_wins = f.f(d.a) < f.f(d.b);
    winner = a_wins ? d.a : d.b;
    opt.tell(d.a, d.b, a_wins ? Outcome::a_better : Outcome::b_better);
  }
  EXPECT_EQ(seen.size(), 6u);  // K duels, K + 1 pushes
}

TEST(InitialDesign, HaltonPointsCoverTheLineWhereUniformOnesClump) {
  // 10 shifted Halton points leave no gap wider than 3/16 for any shift; 10 uniform points do,
  // for some of these seeds (forrester's global basin is 0.26 wide).
  double worst_uniform = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    EXPECT_LE(largest_circular_gap(initial_points("knockout", 9, seed)), 0.1875 + 1e-12) << seed;
    EXPECT_LE(largest_circular_gap(initial_points("halton", 5, seed)), 0.1875 + 1e-12) << seed;
    const std::vector<double> u = initial_points("uniform", 5, seed);
    ASSERT_EQ(u.size(), 10u);
    worst_uniform = std::max(worst_uniform, largest_circular_gap(u));
  }
  EXPECT_GT(worst_uniform, 0.26);
}

TEST(MethodOptions, NewChoicesAreCheckedAndSerialised) {
  MethodOptions o;
  o.initial_design = "sobol";
  EXPECT_THROW(o.check(), std::invalid_argument);
  try {
    o.check();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("initial_design"), std::string::npos);
  }
  o.initial_design = "uniform";
  EXPECT_EQ(options_from_json(options_to_json(o)).initial_design, "uniform");
  EXPECT_THROW(options_from_json(nlohmann::json{{"initial_design", "sobol"}}),
               std::invalid_argument);
  o.eubo_posterior = "laplace";
  EXPECT_EQ(options_from_json(options_to_json(o)).eubo_posterior, "laplace");
  EXPECT_THROW(options_from_json(nlohmann::json{{"eubo_posterior", "mcmc"}}),
               std::invalid_argument);
  o.eubo_first_point = "winner";
  EXPECT_EQ(options_from_json(options_to_json(o)).eubo_first_point, "winner");
  EXPECT_THROW(options_from_json(nlohmann::json{{"eubo_first_point", "loser"}}),
               std::invalid_argument);
}

// Votes on the line: 0.30 beat every other point once; its latent is uncertain.
Optimizer voted_line(const std::string& method) {
  Optimizer opt(unit_line(), method, {}, 5);
  const auto at = [](double x) { return Eigen::VectorXd::Constant(1, x); };
  for (double loser : {0.0, 0.1, 0.55, 0.7, 0.85, 1.0})
    opt.tell(at(0.30), at(loser), Outcome::a_better);
  return opt;
}

TEST(Eubo, KeepsTheNewestWinnerOrTheBestPointAsAStoredPush) {
  for (const std::string keep : {"winner", "best"}) {
    MethodOptions o;
    o.eubo_first_point = keep;
    Optimizer opt(unit_line(), "eubo", o, 5);
    const auto at = [](double x) { return Eigen::VectorXd::Constant(1, x); };
    for (double loser : {0.0, 0.1, 0.55, 0.7, 0.85, 1.0})
      opt.tell(at(0.30), at(loser), Outcome::a_better);
    opt.tell(at(0.9), at(0.2), Outcome::a_better);  // newest winner: 0.9, the best point: 0.3
    const Duel d = opt.next_duel();
    EXPECT_EQ(d.a[0], keep == "winner" ? 0.9 : 0.30) << keep;
    EXPECT_TRUE(d.a_is_known) << keep;
    EXPECT_FALSE(d.b_is_known) << keep;
    EXPECT_GT(std::abs(d.b[0] - d.a[0]), 1e-3) << keep;
  }
}

TEST(LaEi, DoesNotProposeANearCopyOfTheIncumbent) {
  // EI against the incumbent's mean alone rates x = x1 at 0.4 sd(u(x1)) and proposes a point
  // 0.014 from x1 here; on the joint posterior the improvement at x1 is exactly zero (0.10 away).
  Optimizer opt = voted_line("la-ei");
  const Duel d = opt.next_duel();
  EXPECT_EQ(d.a[0], 0.30);
  EXPECT_GT(std::abs(d.b[0] - d.a[0]), 0.05);
}

TEST(EpMuc, FirstPointMaximisesTheEpMeanOverTheBox) {
  Optimizer opt = voted_line("ep-muc");
  const Duel d = opt.next_duel();
  const OptimizerState& s = opt.state();
  const PreferenceData data = make_preference_data(s.comparisons, s.space);
  const Kernel k{kernel_type_from_string(s.options.kernel), s.lengthscales, s.outputscale};
  const EpFit ep = fit_ep(data, k, effective_threshold(data.outcome, s.options.tie_threshold));
  ASSERT_TRUE(ep.result.converged);
  const double at_x1 = ep.posterior.mean(s.space.to_unit(d.a));
  double grid_best = -1e300, grid_argmax = 0;
  for (int i = 0; i <= 1000; ++i) {
    const double m = ep.posterior.mean(Eigen::VectorXd::Constant(1, i / 1000.0));
    if (m > grid_best) grid_best = m, grid_argmax = i / 1000.0;
  }
  EXPECT_GE(at_x1, grid_best - 1e-9);
  EXPECT_NEAR(d.a[0], grid_argmax, 2e-3);
  EXPECT_NE(d.a[0], 0.30);  // not restricted to the training points
}

// The recommendation ranks the training points by EP's posterior mean where the outputscale came
// from the EP evidence. The exact posterior of the same model (skew-GP, by Gibbs draws of the
// duel-space latents) is the judge. The kernel is fixed at a confident scale, like the ones the EP
// evidence learns for an exact voter (a fitted one is not the same on every compiler: the
// sanitizer build once fitted 2.3 for one set). The loss of a choice is how far its exact posterior
// mean is below the exact best's: EP's choices lose far less than the Laplace mean's would.
TEST(Recommendation, RanksTheTrainingPointsLikeTheExactPosterior) {
  Space plane;
  plane.params = {{"x", 0, 1, ""}, {"y", 0, 1, ""}};
  const auto utility = [](const Eigen::VectorXd& x) {
    return -(x - Eigen::Vector2d(0.3, 0.6)).squaredNorm();
  };
  double ep_loss = 0, laplace_loss = 0;
  int ep_exact = 0, laplace_exact = 0;
  const int sets = 24;
  for (int set = 0; set < sets; ++set) {
    Rng rng(1000 + set);
    std::vector<Eigen::VectorXd> points;
    for (int i = 0; i < 14; ++i) {
      const double x = rng.uniform();  // named: the order of constructor arguments is unspecified
      points.push_back(Eigen::Vector2d(x, rng.uniform()));
    }
    OptimizerState state = Optimizer(plane, "ep-muc", MethodOptions{}, 3).state();
    for (int k = 0; k < 18; ++k) {
      const auto a = static_cast<std::size_t>(rng.uniform() * 14);
      const auto b = (a + 1 + static_cast<std::size_t>(rng.uniform() * 13)) % 14;
      state.comparisons.push_back(
          {points[a], points[b],
           utility(points[a]) > utility(points[b]) ? Outcome::a_better : Outcome::b_better});
    }
    state.lengthscales = Eigen::Vector2d(0.3, 0.3);
    state.outputscale = 25.0;
    state.hyper_fitted_at = 18;  // the kernel is current: no refit
    Optimizer opt(state);
    const Eigen::VectorXd recommended = opt.recommend();
    ASSERT_EQ(opt.state().outputscale, 25.0);

    const PreferenceData data = make_preference_data(state.comparisons, state.space);
    const Kernel k{kernel_type_from_string(state.options.kernel), state.lengthscales, 25.0};
    const double threshold = effective_threshold(data.outcome, state.options.tie_threshold);
    const LaplaceFit laplace = fit_laplace(data, k, threshold);
    Eigen::MatrixXd first(data.comparisons(), 2), second(data.comparisons(), 2);
    for (int i = 0; i < data.comparisons(); ++i) {
      first.row(i) = data.X.row(data.first[static_cast<std::size_t>(i)]);
      second.row(i) = data.X.row(data.second[static_cast<std::size_t>(i)]);
    }
    const DuelSpace space(k, first, second, data.outcome, threshold);
    const TruncatedMvn target(space.covariance_llt(), space.lower(), space.upper());
    TmvnSamplerOptions o;
    o.burnin = 1000;
    o.samples = 10000;
    const Eigen::MatrixXd v = sample_tmvn(target, Eigen::VectorXd(), o, rng).samples;
    const Eigen::VectorXd exact = ConditionalPosterior(space, v).mean(data.X).rowwise().mean();
    Eigen::Index exact_best = 0, laplace_best = 0, recommended_index = -1;
    for (Eigen::Index i = 0; i < data.X.rows(); ++i) {
      if (exact[i] > exact[exact_best]) exact_best = i;
      if (laplace.posterior.mean(data.X.row(i).transpose()) >
          laplace.posterior.mean(data.X.row(laplace_best).transpose()))
        laplace_best = i;
      if ((state.space.to_unit(recommended) - data.X.row(i).transpose()).norm() < 1e-12)
        recommended_index = i;
    }
    ASSERT_GE(recommended_index, 0) << "the recommendation is a training point";
    ep_loss += exact[exact_best] - exact[recommended_index];
    laplace_loss += exact[exact_best] - exact[laplace_best];
    ep_exact += recommended_index == exact_best;
    laplace_exact += laplace_best == exact_best;
  }
  std::printf(
      "exact posterior's best point picked: EP %d, Laplace %d of %d; summed loss of the "
      "choices: EP %.3f, Laplace %.3f\n",
      ep_exact, laplace_exact, sets, ep_loss, laplace_loss);
  EXPECT_GE(ep_exact, sets - 2);
  EXPECT_LT(ep_loss, 0.5 * laplace_loss);
}

}  // namespace
}  // namespace prefpush::engine
