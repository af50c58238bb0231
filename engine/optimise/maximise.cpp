#include "optimise/maximise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numeric>

#include "optimise/quasi_random.hpp"

namespace prefpush::engine {
namespace {

struct Wrapped {
  const AcquisitionFn* f;
  Eigen::VectorXd best_x;
  double best = -std::numeric_limits<double>::infinity();
};

double negated(unsigned n, const double* x, double* grad, void* raw) {
  auto* w = static_cast<Wrapped*>(raw);
  const Eigen::VectorXd v = Eigen::Map<const Eigen::VectorXd>(x, n);
  Eigen::VectorXd g;
  const double value = (*w->f)(v, grad ? &g : nullptr);
  if (!std::isfinite(value)) {
    if (grad) std::fill(grad, grad + n, 0.0);
    return 1e100;
  }
  if (value > w->best) {
    w->best = value;
    w->best_x = v;
  }
  if (grad)
    for (unsigned i = 0; i < n; ++i) grad[i] = std::isfinite(g[i]) ? -g[i] : 0.0;
  return -value;
}

}  // namespace

MaximiseResult maximise_on_box(const AcquisitionFn& f, int dim,
                               const std::vector<Eigen::VectorXd>& must_starts,
                               const MaximiseOptions& options, Rng& rng) {
  const Eigen::MatrixXd raw = shifted_halton(std::max(options.raw_samples, 1), dim, rng);
  std::vector<double> values(raw.rows());
  for (Eigen::Index i = 0; i < raw.rows(); ++i) {
    const double v = f(raw.row(i).transpose(), nullptr);
    values[i] = std::isfinite(v) ? v : -std::numeric_limits<double>::infinity();
  }
  std::vector<Eigen::VectorXd> starts = must_starts;
  std::vector<int> order(raw.rows());
  std::iota(order.begin(), order.end(), 0);
  const int best_raw = *std::max_element(order.begin(), order.end(),
                                         [&](int a, int b) { return values[a] < values[b]; });
  starts.push_back(raw.row(best_raw).transpose());
  // Boltzmann selection of further starts among the remaining raw samples.
  double mean = 0, sq = 0;
  int finite = 0;
  for (double v : values)
    if (std::isfinite(v)) mean += v, sq += v * v, ++finite;
  mean /= std::max(finite, 1);
  const double sd = std::sqrt(std::max(sq / std::max(finite, 1) - mean * mean, 1e-300));
  std::vector<double> weight(raw.rows());
  for (Eigen::Index i = 0; i < raw.rows(); ++i)
    weight[i] = (i == best_raw || !std::isfinite(values[i]))
                    ? 0.0
                    : std::exp(std::min((values[i] - mean) / sd, 30.0));
  const int wanted = static_cast<int>(must_starts.size()) + std::max(options.restarts, 1);
  while (static_cast<int>(starts.size()) < wanted) {
    const double total = std::accumulate(weight.begin(), weight.end(), 0.0);
    if (!(total > 0)) break;
    double r = rng.uniform() * total;
    Eigen::Index pick = 0;
    for (; pick < raw.rows() - 1; ++pick) {
      r -= weight[pick];
      if (r <= 0) break;
    }
    starts.push_back(raw.row(pick).transpose());
    weight[pick] = 0.0;
  }

  MaximiseResult best{raw.row(best_raw).transpose(), values[best_raw]};
  const Eigen::VectorXd lower = Eigen::VectorXd::Zero(dim), upper = Eigen::VectorXd::Ones(dim);
  for (const auto& s : starts) {
    MaximiseResult r = maximise_locally(f, s, lower, upper, options.max_evaluations);
    if (r.value > best.value) best = std::move(r);
  }
  return best;
}

MaximiseResult maximise_locally(const AcquisitionFn& f, const Eigen::VectorXd& start,
                                const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                int max_evaluations) {
  const int dim = static_cast<int>(start.size());
  Wrapped w{&f, start.cwiseMax(lower).cwiseMin(upper), -std::numeric_limits<double>::infinity()};
  nlopt::opt opt(nlopt::LD_LBFGS, static_cast<unsigned>(dim));
  opt.set_lower_bounds(std::vector<double>(lower.data(), lower.data() + dim));
  opt.set_upper_bounds(std::vector<double>(upper.data(), upper.data() + dim));
  opt.set_min_objective(negated, &w);
  opt.set_maxeval(max_evaluations);
  opt.set_ftol_rel(1e-9);
  opt.set_xtol_rel(1e-7);
  std::vector<double> x(w.best_x.data(), w.best_x.data() + dim);
  double value = 0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    // Roundoff-limited line searches end here; the best point seen is kept by the wrapper.
  }
  return MaximiseResult{w.best_x, w.best};
}

int argmax_over(const AcquisitionFn& f, const std::vector<Eigen::VectorXd>& candidates) {
  int best = -1;
  double best_value = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const double v = f(candidates[i], nullptr);
    if (std::isfinite(v) && (best < 0 || v > best_value)) {
      best = static_cast<int>(i);
      best_value = v;
    }
  }
  return best < 0 ? 0 : best;
}

}  // namespace prefpush::engine
