#include "strategy/duel_sampling_strategies.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>

#include "math/normal.hpp"
#include "model/sample_path.hpp"

namespace prefpush::engine {
// The paths live as long as the acquisition function that captures them.
namespace {
std::shared_ptr<SamplePaths> paths_for(const OptimizerState& state, SkewStrategy::Context& ctx) {
  return std::make_shared<SamplePaths>(*ctx.space, ctx.v_samples, state.options.rff_features,
                                       *ctx.rng);
}

// Each path's value at x1 (the incumbent) is fixed for the whole proposal.
Eigen::VectorXd values_at(const SamplePaths& p, const Eigen::VectorXd& x1) {
  return p.value(x1);
}
}  // namespace

AcquisitionFn DuelTsStrategy::acquisition(const OptimizerState& state, Context& ctx) {
  auto paths = paths_for(state, ctx);
  return [paths](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    if (!grad) return paths->value(x)[0];
    Eigen::MatrixXd g;
    const double v = paths->value_and_gradient(x, g)[0];
    *grad = g.col(0);
    return v;
  };
}

MaximiseOptions DuelUcbStrategy::optimiser(const OptimizerState& state) const {
  MaximiseOptions o = maximise_options(state, 128, 3);
  o.max_evaluations = 40;  // each evaluation touches every path: keep the budget of HB's maxfun 50
  return o;
}

AcquisitionFn DuelUcbStrategy::acquisition(const OptimizerState& state, Context& ctx) {
  auto paths = paths_for(state, ctx);
  const Eigen::VectorXd at_x1 = values_at(*paths, ctx.x1);
  const int S = paths->paths();
  // Order statistic floor(q S) - 1 (0-based) of the differences, as in the reference code.
  const int k =
      std::clamp(static_cast<int>(std::floor(state.options.ucb_quantile * S)) - 1, 0, S - 1);
  return [paths, at_x1, k](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    Eigen::MatrixXd g;
    const Eigen::VectorXd diff = (grad ? paths->value_and_gradient(x, g) : paths->value(x)) - at_x1;
    std::vector<int> idx(diff.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::nth_element(idx.begin(), idx.begin() + k, idx.end(),
                     [&](int a, int b) { return diff[a] < diff[b]; });
    // The quantile is piecewise one path: its gradient is that path's gradient.
    if (grad) *grad = g.col(idx[k]);
    return diff[idx[k]];
  };
}

MaximiseOptions EiigStrategy::optimiser(const OptimizerState& state) const {
  MaximiseOptions o = maximise_options(state, 128, 3);
  o.max_evaluations = 40;
  return o;
}

AcquisitionFn EiigStrategy::acquisition(const OptimizerState& state, Context& ctx) {
  auto paths = paths_for(state, ctx);
  const Eigen::VectorXd at_x1 = values_at(*paths, ctx.x1);
  const double kappa = state.options.eiig_kappa;
  auto entropy = [](double p) { return -p * std::log(p) - (1 - p) * std::log1p(-p); };
  return [paths, at_x1, kappa, entropy](const Eigen::VectorXd& x, Eigen::VectorXd* grad) {
    Eigen::MatrixXd g;
    const Eigen::VectorXd diff = (grad ? paths->value_and_gradient(x, g) : paths->value(x)) - at_x1;
    const Eigen::Index S = diff.size();
    constexpr double lo = 1e-15, hi = 1 - 1e-15;
    Eigen::VectorXd p(S), dp(S);  // p_s and d p_s / d diff_s
    for (Eigen::Index s = 0; s < S; ++s) {
      const double z = diff[s] / kSqrt2;
      p[s] = std::clamp(normal_cdf(z), lo, hi);
      dp[s] = (p[s] > lo && p[s] < hi) ? normal_pdf(z) / kSqrt2 : 0.0;
    }
    const double pbar = std::clamp(p.mean(), lo, hi);
    double mean_h = 0;
    for (Eigen::Index s = 0; s < S; ++s) mean_h += entropy(p[s]) / static_cast<double>(S);
    const double value = kappa * std::log(pbar) + entropy(pbar) - mean_h;
    if (grad) {
      // d/dx: (kappa / pbar + H'(pbar)) d pbar - mean_s H'(p_s) d p_s, H'(p) = log((1-p)/p).
      const double c = kappa / pbar + std::log((1 - pbar) / pbar);
      Eigen::VectorXd w(S);
      for (Eigen::Index s = 0; s < S; ++s)
        w[s] = (c - std::log((1 - p[s]) / p[s])) * dp[s] / static_cast<double>(S);
      *grad = g * w;
    }
    return value;
  };
}

}  // namespace prefpush::engine
