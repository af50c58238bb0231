#pragma once
// Vocabulary of the engine: the parameter space, duels, outcomes and the data an optimiser holds.
// Every public value is in the caller's units and is a cost (lower is better); the engine's
// models work internally on utility = -cost in the unit box.
#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace prefpush::engine {

struct Parameter {
  std::string name;
  double low = 0.0;
  double high = 1.0;
  std::string unit;
};

// A box of named parameters. Inputs are scaled to the unit box from these declared bounds, never
// from the data (data-derived bounds move as data arrive).
struct Space {
  std::vector<Parameter> params;

  int dim() const { return static_cast<int>(params.size()); }
  // Throws std::invalid_argument naming the offending field.
  void check() const;
  Eigen::VectorXd to_unit(const Eigen::VectorXd& x) const;
  Eigen::VectorXd from_unit(const Eigen::VectorXd& u) const;
  // Throws std::invalid_argument when x has the wrong size, a NaN or a value outside the box.
  void check_point(const Eigen::VectorXd& x, const std::string& what) const;
};

// Whether a unit-box coordinate lies on a face of the box: within 1e-9 of 0 or 1, the roundoff of
// the map from the declared bounds.
inline bool on_a_face(double unit_coordinate) {
  return unit_coordinate <= 1e-9 || unit_coordinate >= 1 - 1e-9;
}

enum class Outcome { a_better, b_better, tie };
const char* to_string(Outcome o);
Outcome outcome_from_string(const std::string& s);  // "a_better"|"b_better"|"tie"

struct Duel {
  Eigen::VectorXd a;
  Eigen::VectorXd b;
  // True when `a` is a point the optimiser has already seen (winner-stays methods, pool mode):
  // a stored experiment can be reused instead of running a new push.
  bool a_is_known = false;
  bool b_is_known = false;
};

struct Comparison {
  Eigen::VectorXd a;  // caller's units
  Eigen::VectorXd b;
  Outcome outcome = Outcome::a_better;
};

struct CostObservation {
  Eigen::VectorXd x;  // caller's units
  double cost = 0.0;
};

struct Prediction {
  Eigen::VectorXd mean;  // cost units of the latent model (arbitrary scale, lower is better)
  Eigen::VectorXd std;
};

}  // namespace prefpush::engine
