#include "model/tmvn_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "model/truncated_normal.hpp"

namespace prefpush::engine {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

void check_bounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper, Eigen::Index n) {
  if (lower.size() != n || upper.size() != n)
    throw std::invalid_argument("TruncatedMvn: bounds must have length " + std::to_string(n));
  for (Eigen::Index i = 0; i < n; ++i)
    if (std::isnan(lower[i]) || std::isnan(upper[i]) || !(lower[i] < upper[i]))
      throw std::invalid_argument("TruncatedMvn: need lower < upper at coordinate " +
                                  std::to_string(i));
}

// One Gibbs update of coordinate j with r = Q v maintained (O(t)).
void gibbs_coordinate(const Eigen::MatrixXd& Q, const Eigen::VectorXd& lower,
                      const Eigen::VectorXd& upper, Eigen::Index j, Eigen::VectorXd& v,
                      Eigen::VectorXd& r, Rng& rng) {
  const double qjj = Q(j, j);
  const double mean = v[j] - r[j] / qjj;  // = -sum_{k != j} Q_jk v_k / Q_jj
  const double sd = 1.0 / std::sqrt(qjj);
  const double z = truncated_standard_normal((lower[j] - mean) / sd, (upper[j] - mean) / sd, rng);
  const double next = mean + sd * z;
  r.noalias() += Q.col(j) * (next - v[j]);  // Q symmetric: column j = row j
  v[j] = next;
}

// Recompute r = Q v this often (in sweeps) to stop rounding drift of the incremental update.
constexpr int kRefreshEvery = 64;

}  // namespace

TruncatedMvn::TruncatedMvn(const Eigen::MatrixXd& covariance, Eigen::VectorXd lower,
                           Eigen::VectorXd upper)
    : lower_(std::move(lower)), upper_(std::move(upper)) {
  if (covariance.rows() != covariance.cols())
    throw std::invalid_argument("TruncatedMvn: covariance must be square");
  check_bounds(lower_, upper_, covariance.rows());
  init(Eigen::LLT<Eigen::MatrixXd>(covariance));
}

TruncatedMvn::TruncatedMvn(const Eigen::LLT<Eigen::MatrixXd>& covariance_llt, Eigen::VectorXd lower,
                           Eigen::VectorXd upper)
    : lower_(std::move(lower)), upper_(std::move(upper)) {
  check_bounds(lower_, upper_, covariance_llt.rows());
  init(covariance_llt);
}

void TruncatedMvn::init(const Eigen::LLT<Eigen::MatrixXd>& llt) {
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument("TruncatedMvn: covariance is not positive definite");
  L_ = llt.matrixL();
  const Eigen::Index n = L_.rows();
  Q_ = llt.solve(Eigen::MatrixXd::Identity(n, n));
  Q_ = 0.5 * (Q_ + Q_.transpose());
}

bool TruncatedMvn::contains(const Eigen::VectorXd& v) const {
  if (v.size() != lower_.size() || !v.allFinite()) return false;
  return (v.array() > lower_.array()).all() && (v.array() < upper_.array()).all();
}

Eigen::VectorXd TruncatedMvn::repair(const Eigen::VectorXd& start, Rng& rng) const {
  const Eigen::Index n = dim();
  if (start.size() > n)
    throw std::invalid_argument("TruncatedMvn::repair: start has " + std::to_string(start.size()) +
                                " entries, the target " + std::to_string(n));
  Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
  v.head(start.size()) = start;
  if (contains(v)) return v;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) v[i] = 0.0;
    v[i] = std::clamp(v[i], lower_[i], upper_[i]);
  }
  // A sweep leaves every coordinate strictly inside unless a draw rounds onto a bound; allow a
  // few more sweeps for that (probability ~1e-16 per draw).
  for (int attempt = 0; attempt < 8; ++attempt) {
    gibbs_sweep(v, rng);
    if (contains(v)) return v;
  }
  throw std::runtime_error("TruncatedMvn::repair: no feasible state found");
}

void TruncatedMvn::gibbs_sweep(Eigen::VectorXd& v, Rng& rng) const {
  Eigen::VectorXd r = Q_ * v;
  for (Eigen::Index j = 0; j < dim(); ++j) gibbs_coordinate(Q_, lower_, upper_, j, v, r, rng);
}

void TruncatedMvn::liness_step(Eigen::VectorXd& v, Rng& rng) const {
  const Eigen::Index n = dim();
  Eigen::VectorXd z(n);
  for (Eigen::Index i = 0; i < n; ++i) z[i] = rng.normal();
  const Eigen::VectorXd nu = L_ * z;

  // Infeasible arcs of theta in [0, 2 pi): v_i cos(theta) + nu_i sin(theta) = rho cos(theta - phi).
  std::vector<std::pair<double, double>> arcs;
  auto add_arc = [&arcs](double start, double length) {
    if (length <= 0.0) return;
    if (length >= kTwoPi) {
      arcs.emplace_back(0.0, kTwoPi);
      return;
    }
    double s = std::fmod(start, kTwoPi);
    if (s < 0.0) s += kTwoPi;
    const double e = s + length;
    if (e <= kTwoPi) {
      arcs.emplace_back(s, e);
    } else {
      arcs.emplace_back(s, kTwoPi);
      arcs.emplace_back(0.0, e - kTwoPi);
    }
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    const double rho = std::hypot(v[i], nu[i]);
    if (rho == 0.0) continue;  // the coordinate stays at 0, which is feasible (v is)
    const double phi = std::atan2(nu[i], v[i]);
    if (lower_[i] > -rho) {  // rho cos(theta - phi) <= lower for |theta - phi| >= alpha
      const double alpha = std::acos(std::clamp(lower_[i] / rho, -1.0, 1.0));
      add_arc(phi + alpha, kTwoPi - 2.0 * alpha);
    }
    if (upper_[i] < rho) {  // rho cos(theta - phi) >= upper for |theta - phi| <= beta
      const double beta = std::acos(std::clamp(upper_[i] / rho, -1.0, 1.0));
      add_arc(phi - beta, 2.0 * beta);
    }
  }
  std::sort(arcs.begin(), arcs.end());
  // Complement of the union: the feasible set, as a list of disjoint intervals.
  std::vector<std::pair<double, double>> feasible;
  double cursor = 0.0;
  for (const auto& [s, e] : arcs) {
    if (s > cursor) feasible.emplace_back(cursor, s);
    cursor = std::max(cursor, e);
  }
  if (cursor < kTwoPi) feasible.emplace_back(cursor, kTwoPi);
  double total = 0.0;
  for (const auto& [s, e] : feasible) total += e - s;
  if (!(total > 0.0)) return;  // degenerate slice (rounding): keep the state, still a valid move

  // Uniform theta on the feasible set. A draw at the very edge of an arc can round outside the
  // box; redraw then (rare), and keep the state if that keeps happening.
  for (int attempt = 0; attempt < 16; ++attempt) {
    double u = rng.uniform() * total;
    double theta = feasible.back().second;
    for (const auto& [s, e] : feasible) {
      if (u < e - s) {
        theta = s + u;
        break;
      }
      u -= e - s;
    }
    Eigen::VectorXd next = v * std::cos(theta) + nu * std::sin(theta);
    if (contains(next)) {
      v = std::move(next);
      return;
    }
  }
}

void TmvnSamplerOptions::check() const {
  if (kind != Kind::gibbs && kind != Kind::liness)
    throw std::invalid_argument("TmvnSamplerOptions.kind: not gibbs or liness");
  if (burnin < 0)
    throw std::invalid_argument("TmvnSamplerOptions.burnin must be >= 0, got " +
                                std::to_string(burnin));
  if (samples < 0)
    throw std::invalid_argument("TmvnSamplerOptions.samples must be >= 0, got " +
                                std::to_string(samples));
  if (thin < 1)
    throw std::invalid_argument("TmvnSamplerOptions.thin must be >= 1, got " +
                                std::to_string(thin));
}

TmvnSamplerOptions::Kind tmvn_kind_from_string(const std::string& s) {
  if (s == "gibbs") return TmvnSamplerOptions::Kind::gibbs;
  if (s == "liness") return TmvnSamplerOptions::Kind::liness;
  throw std::invalid_argument("sampler: '" + s + "' is not one of gibbs, liness");
}

TmvnDraws sample_tmvn(const TruncatedMvn& target, const Eigen::VectorXd& start,
                      const TmvnSamplerOptions& options, Rng& rng) {
  options.check();
  const Eigen::Index n = target.dim();
  TmvnDraws out;
  out.samples.resize(options.samples, n);
  // No comparisons yet: nothing to sample (and row views of a matrix without columns would offset
  // a null pointer, which UBSan rejects).
  if (n == 0) return out;
  Eigen::VectorXd v = target.repair(start, rng);

  const Eigen::MatrixXd& Q = target.precision();
  Eigen::VectorXd r = Q * v;
  long sweep_count = 0;
  auto sweep = [&]() {
    if (options.kind == TmvnSamplerOptions::Kind::gibbs) {
      if (++sweep_count % kRefreshEvery == 0) r.noalias() = Q * v;
      for (Eigen::Index j = 0; j < n; ++j)
        gibbs_coordinate(Q, target.lower(), target.upper(), j, v, r, rng);
    } else {
      target.liness_step(v, rng);
    }
  };
  for (int b = 0; b < options.burnin; ++b) sweep();
  for (int s = 0; s < options.samples; ++s) {
    for (int k = 0; k < options.thin; ++k) sweep();
    out.samples.row(s) = v.transpose();
  }
  out.final_state = std::move(v);
  return out;
}

}  // namespace prefpush::engine
