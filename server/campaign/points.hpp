#pragma once
// Matching a proposed point to a stored experiment. A proposal that is a stored push
// (winner-stays incumbent, pool point, exact repeat) reuses it; the engine hands such points
// back through the unit box, so from_unit(to_unit(x)) may differ from x in the last bits: two
// points are the same when every coordinate agrees within 1e-9 of its parameter's range.
#include <Eigen/Dense>
#include <cmath>
#include <optional>
#include <vector>

#include "core/types.hpp"

namespace prefpush::campaign {

inline bool same_point(const engine::Space& s, const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  if (x.size() != y.size() || x.size() != s.dim()) return false;
  for (int i = 0; i < s.dim(); ++i)
    if (std::abs(x[i] - y[i]) > 1e-9 * (s.params[i].high - s.params[i].low)) return false;
  return true;
}

// Index of the first stored point that is the same as x.
inline std::optional<std::size_t> find_stored(const engine::Space& s,
                                              const std::vector<Eigen::VectorXd>& stored,
                                              const Eigen::VectorXd& x) {
  for (std::size_t i = 0; i < stored.size(); ++i)
    if (same_point(s, stored[i], x)) return i;
  return std::nullopt;
}

}  // namespace prefpush::campaign
