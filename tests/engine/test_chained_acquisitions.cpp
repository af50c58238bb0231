// The input gradients of every acquisition chained through a posterior (EUBO jointly and with one
// side kept, LA-EI and EP-MUC on the joint posterior of the duel's two latents, HB-EI and HB-UCB
// on the hallucination posterior) against central finite differences of the values, on Laplace
// and EP fits of noisy votes and at points spread over the box.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "acquisition/chained_acquisitions.hpp"
#include "model/duel_space.hpp"
#include "model/ep.hpp"
#include "model/laplace.hpp"
#include "rng.hpp"

namespace prefpush::engine {
namespace {

constexpr int kDim = 3;

// n random points in the unit cube and m noisy votes on a hidden utility (no ties).
PreferenceData noisy_votes(int n, int m, std::uint64_t seed) {
  Rng rng(seed);
  PreferenceData data;
  data.X.resize(n, kDim);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < kDim; ++j) data.X(i, j) = rng.uniform();
  auto u = [&](int i) { return std::sin(4 * data.X(i, 0)) - 2 * data.X(i, 1) * data.X(i, 2); };
  for (int k = 0; k < m; ++k) {
    const int a = static_cast<int>(rng.below(n));
    int b = static_cast<int>(rng.below(n - 1));
    if (b >= a) ++b;
    data.first.push_back(a);
    data.second.push_back(b);
    data.outcome.push_back(u(a) - u(b) + 0.3 * rng.normal() > 0 ? Outcome::a_better
                                                                : Outcome::b_better);
  }
  return data;
}

const Kernel& test_kernel() {
  static const Kernel k{KernelType::se, Eigen::Vector3d(0.25, 0.4, 0.6), 3.0};
  return k;
}

std::vector<Eigen::VectorXd> spread_points(int count, int dim, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (int i = 0; i < count; ++i) {
    Eigen::VectorXd x(dim);
    for (int j = 0; j < dim; ++j) x[j] = 0.05 + 0.9 * rng.uniform();
    out.push_back(x);
  }
  return out;
}

// Analytic gradient of f against central differences at x (relative + absolute tolerance).
void expect_gradient_matches(const AcquisitionFn& f, const Eigen::VectorXd& x,
                             const std::string& what) {
  Eigen::VectorXd g;
  const double v = f(x, &g);
  ASSERT_TRUE(std::isfinite(v)) << what;
  ASSERT_EQ(g.size(), x.size()) << what;
  const double h = 1e-6;
  double scale = 0;
  for (Eigen::Index j = 0; j < x.size(); ++j) scale = std::max(scale, std::abs(g[j]));
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const double fd = (f(xp, nullptr) - f(xm, nullptr)) / (2 * h);
    EXPECT_NEAR(g[j], fd, 1e-6 + 1e-5 * std::max(scale, std::abs(fd)))
        << what << ", coordinate " << j << " at " << x.transpose();
  }
  // The value does not depend on whether a gradient was asked.
  EXPECT_EQ(v, f(x, nullptr)) << what;
}

struct NamedPosterior {
  std::string name;
  LatentPosterior posterior;
};

std::vector<NamedPosterior> posteriors() {
  const PreferenceData data = noisy_votes(14, 20, 31);
  const LaplaceFit la = fit_laplace(data, test_kernel(), 0.0);
  const EpFit ep = fit_ep(data, test_kernel(), 0.0);
  EXPECT_TRUE(la.result.converged);
  EXPECT_TRUE(ep.result.converged);
  return {{"laplace", la.posterior}, {"ep", ep.posterior}};
}

TEST(ChainedAcquisitions, EuboJointGradientMatchesFiniteDifferences) {
  for (const auto& [name, post] : posteriors()) {
    const AcquisitionFn f = eubo_joint(post, kDim);
    for (const Eigen::VectorXd& z : spread_points(6, 2 * kDim, 1))
      expect_gradient_matches(f, z, "eubo_joint/" + name);
  }
}

TEST(ChainedAcquisitions, EuboWithAKeptSideMatchesTheJointFormAndFiniteDifferences) {
  for (const auto& [name, post] : posteriors()) {
    const Eigen::VectorXd x1 = post.points().row(2).transpose();  // a stored push
    const AcquisitionFn f = eubo_against(post, x1);
    const AcquisitionFn joint = eubo_joint(post, kDim);
    for (const Eigen::VectorXd& x : spread_points(6, kDim, 2)) {
      expect_gradient_matches(f, x, "eubo_against/" + name);
      Eigen::VectorXd z(2 * kDim), gz, gx;
      z << x1, x;
      EXPECT_DOUBLE_EQ(f(x, &gx), joint(z, &gz));
      EXPECT_LT((gx - gz.tail(kDim)).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

TEST(ChainedAcquisitions, LaEiAndEpMucGradientsMatchFiniteDifferences) {
  for (const auto& [name, post] : posteriors()) {
    for (const Eigen::VectorXd& x1 : {Eigen::VectorXd(post.points().row(0).transpose()),
                                      Eigen::VectorXd(Eigen::Vector3d(0.5, 0.5, 0.5))}) {
      const AcquisitionFn ei = ei_against(post, x1), muc = muc_against(post, x1);
      for (const Eigen::VectorXd& x : spread_points(6, kDim, 3)) {
        expect_gradient_matches(ei, x, "la-ei/" + name);
        expect_gradient_matches(muc, x, "ep-muc/" + name);
      }
    }
  }
}

TEST(ChainedAcquisitions, HallucinationGradientsMatchFiniteDifferences) {
  const PreferenceData data = noisy_votes(14, 20, 32);
  const int t = data.comparisons();
  Eigen::MatrixXd first(t, kDim), second(t, kDim);
  std::vector<Outcome> outcomes;
  for (int i = 0; i < t; ++i) {
    first.row(i) = data.X.row(data.first[i]);
    second.row(i) = data.X.row(data.second[i]);
    outcomes.push_back(data.outcome[i]);
  }
  const DuelSpace space(test_kernel(), first, second, outcomes, 0.0);
  // One hallucinated v inside the box the votes define (v < 0: the first point won).
  Eigen::MatrixXd v(1, t);
  for (int i = 0; i < t; ++i)
    v(0, i) = (outcomes[i] == Outcome::a_better ? -1.0 : 1.0) * (0.3 + 0.4 * (i % 3));
  auto post = std::make_shared<const ConditionalPosterior>(space, v);
  const Eigen::VectorXd x1 = first.row(0).transpose();
  const double incumbent = post->at(x1, false).mean[0];
  const AcquisitionFn ei = hb_ei(post, incumbent), ucb = hb_ucb(post, 2.0);
  for (const Eigen::VectorXd& x : spread_points(8, kDim, 4)) {
    expect_gradient_matches(ei, x, "hb-ei");
    expect_gradient_matches(ucb, x, "hb-ucb");
  }
}

}  // namespace
}  // namespace prefpush::engine
