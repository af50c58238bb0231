#include "method_options.hpp"

#include <cmath>
#include <stdexcept>

#include "core/message_text.hpp"

namespace prefpush::engine {
namespace {
void require(bool ok, const std::string& field, const std::string& value, const std::string& rule) {
  if (!ok) throw std::invalid_argument("options." + field + " = " + value + ": " + rule);
}
std::string str(double v) {
  return shortest_text(v);
}
std::string str(int v) {  // integers print as integers ("= 0", not "= 0.000000")
  return std::to_string(v);
}
}  // namespace

void MethodOptions::check() const {
  require(initial_random_duels >= 0, "initial_random_duels", str(initial_random_duels),
          "must be >= 0");
  require(initial_design == "knockout" || initial_design == "halton" || initial_design == "uniform",
          "initial_design", initial_design, "must be 'knockout', 'halton' or 'uniform'");
  require(kernel == "se" || kernel == "matern52", "kernel", kernel, "must be 'se' or 'matern52'");
  require(std::isfinite(tie_threshold) && tie_threshold > 0 && tie_threshold < 5, "tie_threshold",
          str(tie_threshold), "must be in (0, 5)");
  require(refit_every >= 1, "refit_every", str(refit_every), "must be >= 1");
  require(refit_every_late >= 1, "refit_every_late", str(refit_every_late), "must be >= 1");
  require(refit_late_after >= 0, "refit_late_after", str(refit_late_after), "must be >= 0");
  require(hyper_starts >= 1 && hyper_starts <= 64, "hyper_starts", str(hyper_starts),
          "must be in [1, 64]");
  require(std::isfinite(face_margin) && face_margin >= 0 && face_margin <= 0.25, "face_margin",
          str(face_margin), "must be in [0, 0.25]");
  require(std::isfinite(fixed_outputscale) &&
              (fixed_outputscale == 0 || (fixed_outputscale >= 0.05 && fixed_outputscale <= 1e6)),
          "fixed_outputscale", str(fixed_outputscale), "must be 0 (learned) or in [0.05, 1e6]");
  require(raw_samples >= 0 && raw_samples <= 100000, "raw_samples", str(raw_samples),
          "must be in [0, 100000]");
  require(restarts >= 0 && restarts <= 256, "restarts", str(restarts), "must be in [0, 256]");
  require(eubo_posterior == "ep" || eubo_posterior == "laplace", "eubo_posterior", eubo_posterior,
          "must be 'ep' or 'laplace'");
  require(eubo_first_point == "free" || eubo_first_point == "winner" || eubo_first_point == "best",
          "eubo_first_point", eubo_first_point, "must be 'free', 'winner' or 'best'");
  require(std::isfinite(ucb_quantile) && ucb_quantile > 0.5 && ucb_quantile < 1, "ucb_quantile",
          str(ucb_quantile), "must be in (0.5, 1)");
  require(std::isfinite(ucb_beta_sqrt) && ucb_beta_sqrt >= 0 && ucb_beta_sqrt <= 100,
          "ucb_beta_sqrt", str(ucb_beta_sqrt), "must be in [0, 100]");
  require(std::isfinite(eiig_kappa) && eiig_kappa >= 0 && eiig_kappa <= 100, "eiig_kappa",
          str(eiig_kappa), "must be in [0, 100]");
  require(sampler == "gibbs" || sampler == "liness", "sampler", sampler,
          "must be 'gibbs' or 'liness'");
  require(mcmc_burnin >= 0 && mcmc_burnin <= 100000, "mcmc_burnin", str(mcmc_burnin),
          "must be in [0, 100000]");
  require(mcmc_samples >= 1 && mcmc_samples <= 100000, "mcmc_samples", str(mcmc_samples),
          "must be in [1, 100000]");
  require(mcmc_thin >= 1 && mcmc_thin <= 1000, "mcmc_thin", str(mcmc_thin), "must be in [1, 1000]");
  require(rff_features >= 16 && rff_features <= 20000, "rff_features", str(rff_features),
          "must be in [16, 20000]");
}

}  // namespace prefpush::engine
