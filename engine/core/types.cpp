#include "core/types.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/message_text.hpp"

namespace prefpush::engine {

void Space::check() const {
  if (params.empty()) throw std::invalid_argument("space: needs at least one parameter");
  // The quasi-random designs (optimise/quasi_random.hpp) have 24 bases, and EUBO optimises both
  // points of a duel jointly in 2 * dim dimensions.
  if (params.size() > 12) throw std::invalid_argument("space: at most 12 parameters");
  for (std::size_t i = 0; i < params.size(); ++i) {
    const auto& p = params[i];
    const std::string field = "space[" + std::to_string(i) + "]";
    if (p.name.empty()) throw std::invalid_argument(field + ".name: must not be empty");
    // A name is shown in the UI, exported as a CSV column and given back in ?vary=: printable.
    if (p.name.size() > 64) throw std::invalid_argument(field + ".name: at most 64 bytes");
    if (has_control_character(p.name))
      throw std::invalid_argument(field + ".name: must not hold control characters");
    if (!std::isfinite(p.low) || !std::isfinite(p.high))
      throw std::invalid_argument(field + " (" + p.name + "): bounds must be finite numbers");
    if (!(p.low < p.high))
      throw std::invalid_argument(field + " (" + p.name + "): low (" + shortest_text(p.low) +
                                  ") must be below high (" + shortest_text(p.high) + ")");
    // The unit box divides by the width: it must be a finite number that leaves room for
    // distinct points (-1e308..1e308 overflows to inf and made every proposal NaN).
    const double width = p.high - p.low;
    if (!std::isfinite(width) ||
        width <= 1e-12 * std::max({std::abs(p.low), std::abs(p.high), 1e-300}))
      throw std::invalid_argument(field + " (" + p.name +
                                  "): high - low must be a finite, representable width");
    for (std::size_t j = 0; j < i; ++j)
      if (params[j].name == p.name)
        throw std::invalid_argument(field + ".name: duplicate parameter name '" + p.name + "'");
  }
}

Eigen::VectorXd Space::to_unit(const Eigen::VectorXd& x) const {
  Eigen::VectorXd u(dim());
  for (int i = 0; i < dim(); ++i) u[i] = (x[i] - params[i].low) / (params[i].high - params[i].low);
  return u;
}

Eigen::VectorXd Space::from_unit(const Eigen::VectorXd& u) const {
  Eigen::VectorXd x(dim());
  for (int i = 0; i < dim(); ++i) {
    // Clamp so that rounding never puts a proposal outside the declared box.
    const double v = params[i].low + u[i] * (params[i].high - params[i].low);
    x[i] = std::min(std::max(v, params[i].low), params[i].high);
  }
  return x;
}

void Space::check_point(const Eigen::VectorXd& x, const std::string& what) const {
  if (x.size() != dim())
    throw std::invalid_argument(what + ": has " + std::to_string(x.size()) +
                                " components, the space has " + std::to_string(dim()));
  for (int i = 0; i < dim(); ++i) {
    if (!std::isfinite(x[i]))
      throw std::invalid_argument(what + ": component " + params[i].name + " is not a number");
    if (x[i] < params[i].low || x[i] > params[i].high)
      throw std::invalid_argument(what + ": " + params[i].name + " = " + shortest_text(x[i]) +
                                  " is outside [" + shortest_text(params[i].low) + ", " +
                                  shortest_text(params[i].high) + "]");
  }
}

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::a_better:
      return "a_better";
    case Outcome::b_better:
      return "b_better";
    case Outcome::tie:
      return "tie";
  }
  return "?";
}

Outcome outcome_from_string(const std::string& s) {
  if (s == "a_better") return Outcome::a_better;
  if (s == "b_better") return Outcome::b_better;
  if (s == "tie") return Outcome::tie;
  throw std::invalid_argument("outcome: '" + s + "' is not one of a_better, b_better, tie");
}

}  // namespace prefpush::engine
