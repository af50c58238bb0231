#pragma once
// The step-wise ask/tell optimiser that the server, the bench and users' scripts all drive.
//
//   Optimizer opt(space, "eubo", options, seed);
//   Duel d = opt.next_duel();           // model fit + acquisition
//   opt.tell(d.a, d.b, Outcome::a_better);
//   Eigen::VectorXd best = opt.recommend();
//
// tell() only appends data; all model work happens in next_duel()/recommend()/predict(). The whole
// state (data, hyperparameters, warm starts, chain state) is in OptimizerState, so an optimiser
// rebuilt from a saved state proposes exactly the same next duel. Deterministic for a given seed.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "method_options.hpp"
#include "optimizer_state.hpp"

namespace prefpush::engine {

class Strategy;

class Optimizer {
 public:
  // Throws std::invalid_argument on an invalid space, options or an unknown method.
  Optimizer(Space space, std::string method, MethodOptions options, std::uint64_t seed);
  explicit Optimizer(OptimizerState state);
  ~Optimizer();
  Optimizer(Optimizer&&) noexcept;
  Optimizer& operator=(Optimizer&&) noexcept;

  // The next duel. With a non-empty pool both points are taken from the pool (recorded pushes:
  // no new experiment runs); pool points are in the caller's units.
  Duel next_duel(const std::vector<Eigen::VectorXd>& pool = {});
  void tell(const Eigen::VectorXd& a, const Eigen::VectorXd& b, Outcome outcome);
  // Scalar cost of an experiment: only the reference method bo-ei uses it; others ignore it.
  void tell_cost(const Eigen::VectorXd& x, double cost);

  // The point the model believes best (caller's units).
  Eigen::VectorXd recommend();
  // Posterior of the latent cost at the rows of X (caller's units).
  Prediction predict(const Eigen::MatrixXd& X);

  const OptimizerState& state() const { return state_; }
  const Space& space() const { return state_.space; }
  const std::string& method() const { return state_.method; }

 private:
  void snap_to_seen(Eigen::VectorXd& unit, bool& known) const;
  OptimizerState state_;
  std::unique_ptr<Strategy> strategy_;
};

// Names of the registered methods, in the order of architecture.md.
std::vector<std::string> method_names();
bool is_method(const std::string& name);
// Methods that see the scalar costs (tell_cost): only the reference "bo-ei".
bool uses_costs(const std::string& name);

}  // namespace prefpush::engine
