#pragma once
// Quasi-random points in the unit cube: the Halton sequence with a random Cranley-Patterson shift
// (mod 1), so raw acquisition samples cover the box evenly and differ between iterations.
#include <Eigen/Dense>
#include <vector>

#include "rng.hpp"

namespace prefpush::engine {

// n points (rows) in [0, 1)^dim; dim <= 24.
Eigen::MatrixXd shifted_halton(int n, int dim, Rng& rng);

}  // namespace prefpush::engine
