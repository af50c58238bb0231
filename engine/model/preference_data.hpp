#pragma once
// Comparisons in the form the models use: unique points (unit box) and index pairs. Points closer
// than `atol` in the infinity norm are consolidated into one, as BoTorch does (PR #1754):
// comparing again and again against the incumbent would otherwise duplicate rows of K and make it
// singular. The caller's comparison log is only read, never modified (BoTorch PR #1811).
#include <vector>

#include "core/types.hpp"

namespace prefpush::engine {

// Points closer than this in the infinity norm of the unit box are one experiment.
inline constexpr double kSamePointTolerance = 1e-4;

struct PreferenceData {
  Eigen::MatrixXd X;        // n unique points, rows, unit box
  std::vector<int> first;   // comparison k: index of its first point in X
  std::vector<int> second;  // comparison k: index of its second point
  std::vector<Outcome> outcome;

  int points() const { return static_cast<int>(X.rows()); }
  int comparisons() const { return static_cast<int>(first.size()); }
  // D: m x n, +1 at the first point and -1 at the second point of each comparison.
  Eigen::MatrixXd difference_matrix() const;
};

PreferenceData make_preference_data(const std::vector<Comparison>& comparisons, const Space& space,
                                    double atol = kSamePointTolerance);

}  // namespace prefpush::engine
