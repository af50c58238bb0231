// The hyperparameter fit: its priors (model/lengthscale_prior.hpp, model/hyperparameters.hpp) and
// the outputscale chosen by the EP evidence (model/outputscale_selection.hpp); for the priors
// the mode the comments promise, and gradients against finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include "method_options.hpp"
#include "model/hyperparameters.hpp"
#include "model/laplace.hpp"
#include "model/lengthscale_prior.hpp"
#include "model/outputscale_selection.hpp"
#include "rng.hpp"
#include "serialise/optimizer_json.hpp"

namespace prefpush::engine {
namespace {

// log_density(theta) is the Gamma log density of the lengthscale l = exp(theta) itself (no
// Jacobian), so the fit's MAP in theta lands on the Gamma's mode in l.
double density(const LengthscalePrior& p, double l) {
  return std::exp(p.log_density(std::log(l), nullptr));
}

// The lengthscale of highest density, by a fine scan.
double scanned_mode(const LengthscalePrior& p) {
  double best_l = 0, best = -1e300;
  for (int i = 1; i <= 200000; ++i) {
    const double l = i * 1e-5;
    const double v = p.log_density(std::log(l), nullptr);
    if (v > best) best = v, best_l = l;
  }
  return best_l;
}

TEST(LengthscalePrior, ModeIs035From4DUpAndShrinksAsSqrtDBelow) {
  for (int d : {1, 2, 3, 4, 6, 10}) {
    const LengthscalePrior p(d);
    const double expected = 0.175 * std::sqrt(static_cast<double>(std::min(d, 4)));
    EXPECT_NEAR(p.mode(), expected, 1e-12) << d;
    EXPECT_NEAR(scanned_mode(p), expected, 2e-5) << d;
  }
}

TEST(LengthscalePrior, IsTheGammaOfShape5And95PercentIsBelow081In4D) {
  // Tail mass above x by midpoint quadrature of the density, against the closed form of a Gamma
  // of integer shape 5: P(L > x) = exp(-r x) sum_{i<5} (r x)^i / i!.
  const LengthscalePrior p(4);
  const double x = 0.81, rx = p.rate * x;
  double total = 0, above = 0;
  for (int i = 0; i < 400000; ++i) {
    const double l = (i + 0.5) * 1e-5;
    total += density(p, l);
    if (l > x) above += density(p, l);
  }
  const double closed =
      std::exp(-rx) * (1 + rx + rx * rx / 2 + std::pow(rx, 3) / 6 + std::pow(rx, 4) / 24);
  EXPECT_NEAR(above / total, closed, 1e-6);
  EXPECT_LT(closed, 0.05);
  EXPECT_GT(closed, 0.04);  // a soft bound, not a cap: longer lengthscales stay possible
}

TEST(Hyperprior, GradientMatchesFiniteDifferences) {
  Eigen::VectorXd theta(4);
  theta << std::log(0.2), std::log(0.7), std::log(1.5), std::log(5.0);
  Eigen::VectorXd grad;
  log_hyperprior(theta, &grad);
  ASSERT_EQ(grad.size(), 4);
  for (int j = 0; j < 4; ++j) {
    const double h = 1e-6;
    Eigen::VectorXd tp = theta, tm = theta;
    tp[j] += h;
    tm[j] -= h;
    const double fd = (log_hyperprior(tp, nullptr) - log_hyperprior(tm, nullptr)) / (2 * h);
    EXPECT_NEAR(grad[j], fd, 1e-6 * (1 + std::abs(fd))) << j;
  }
}

TEST(Hyperprior, DefaultKernelSitsAtThePriorMode) {
  const Kernel k = default_kernel(KernelType::se, 6);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(k.lengthscales[j], 0.35, 1e-12);
}

// 40 comparisons of random pairs of 2-D points under a smooth utility; a share `flip` of the
// votes reversed (a noisy voter).
PreferenceData votes(double flip, std::uint64_t seed) {
  Rng rng(seed);
  PreferenceData data;
  const int n = 40;
  data.X.resize(2 * n, 2);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) data.X(2 * k + i, j) = rng.uniform();
    auto u = [&](int r) {
      return std::sin(6 * data.X(r, 0)) + std::cos(5 * data.X(r, 1)) + data.X(r, 0);
    };
    const bool a_wins = (u(2 * k) > u(2 * k + 1)) != (rng.uniform() < flip);
    data.first.push_back(2 * k);
    data.second.push_back(2 * k + 1);
    data.outcome.push_back(a_wins ? Outcome::a_better : Outcome::b_better);
  }
  return data;
}

double fitted_outputscale(const PreferenceData& data, OutputscaleEvidence evidence) {
  Rng rng(3);
  return fit_preference_hyperparameters(data, default_kernel(KernelType::se, 2), 0.0, 4, rng, {},
                                        evidence)
      .kernel.outputscale;
}

TEST(OutputscaleEvidence, TheEpEvidenceLearnsAnExactVoterAsConfidentAndANoisyOneAsNoisy) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const double exact_ep = fitted_outputscale(votes(0.0, seed), OutputscaleEvidence::ep);
    const double noisy_ep = fitted_outputscale(votes(0.25, seed), OutputscaleEvidence::ep);
    const double exact_la = fitted_outputscale(votes(0.0, seed), OutputscaleEvidence::laplace);
    const double noisy_la = fitted_outputscale(votes(0.25, seed), OutputscaleEvidence::laplace);
    // Seen: EP 72-290 against 0.57-1.6; Laplace 4.4 against 1.2-1.7, its prior holding both.
    EXPECT_GT(exact_ep, 10 * noisy_ep) << seed;
    EXPECT_LT(noisy_ep, 2.0) << seed;
    EXPECT_GT(exact_ep / noisy_ep, 3 * exact_la / noisy_la) << seed;
  }
}

TEST(OutputscaleEvidence, TheHillClimbOfAWarmRefitFindsTheFullSearchsChoice) {
  for (double flip : {0.0, 0.25}) {
    const PreferenceData data = votes(flip, 7);
    Kernel k = default_kernel(KernelType::se, 2);
    const double full = select_outputscale(data, k, 0.0, true);
    for (double start : {0.05, 2.0, 290.0, 13000.0}) {
      k.outputscale = start;
      EXPECT_DOUBLE_EQ(select_outputscale(data, k, 0.0, false), full) << flip << " " << start;
    }
  }
}

// options.fixed_outputscale: the fit keeps that confidence and fits the lengthscales at it. The
// check of the lengthscales is independent of the optimiser: the Laplace evidence plus the prior,
// evaluated directly, is not higher at the six neighbours 5 % away in one or both lengthscales.
TEST(FixedOutputscale, TheFitKeepsItAndFitsTheLengthscalesAtIt) {
  for (double fixed : {0.5, 10000.0}) {
    const PreferenceData data = votes(0.0, 5);
    Rng rng(3);
    const Kernel k = fit_preference_hyperparameters(data, default_kernel(KernelType::se, 2), 0.0, 4,
                                                    rng, {}, OutputscaleEvidence::ep, fixed)
                         .kernel;
    EXPECT_EQ(k.outputscale, fixed);
    auto log_posterior = [&](const Kernel& c) {
      return fit_laplace(data, c, 0.0).result.log_evidence +
             log_hyperprior(kernel_to_theta(c), nullptr);
    };
    const double at_fit = log_posterior(k);
    for (int j = 0; j < 2; ++j)
      for (double step : {-0.05, 0.05}) {
        Kernel c = k;
        c.lengthscales[j] *= std::exp(step);
        if (c.lengthscales[j] < 0.05 || c.lengthscales[j] > 10) continue;  // outside the bounds
        EXPECT_LE(log_posterior(c), at_fit + 1e-3) << fixed << " " << j << " " << step;
      }
    for (double diag : {-0.05, 0.05}) {
      Kernel c = k;
      c.lengthscales *= std::exp(diag);
      if (c.lengthscales.minCoeff() < 0.05 || c.lengthscales.maxCoeff() > 10) continue;
      EXPECT_LE(log_posterior(c), at_fit + 1e-3) << fixed << " " << diag;
    }
  }
  // Learned by default; 0 or a value in [0.05, 1e6]; round trips through JSON.
  EXPECT_EQ(MethodOptions{}.fixed_outputscale, 0.0);
  EXPECT_EQ(options_from_json(options_to_json(options_from_json({{"fixed_outputscale", 1e4}})))
                .fixed_outputscale,
            1e4);
  for (const double bad : {-1.0, 0.01, 2e6, 1e308, std::nan("")}) {
    MethodOptions o;
    o.fixed_outputscale = bad;
    EXPECT_THROW(o.check(), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace prefpush::engine
