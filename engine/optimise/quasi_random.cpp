#include "optimise/quasi_random.hpp"

#include <cmath>
#include <stdexcept>

namespace prefpush::engine {
namespace {
constexpr int kPrimes[] = {2,  3,  5,  7,  11, 13, 17, 19, 23, 29, 31, 37,
                           41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89};

double radical_inverse(long long i, int base) {
  double f = 1.0, r = 0.0;
  while (i > 0) {
    f /= base;
    r += f * static_cast<double>(i % base);
    i /= base;
  }
  return r;
}
}  // namespace

Eigen::MatrixXd shifted_halton(int n, int dim, Rng& rng) {
  if (dim > 24) throw std::invalid_argument("shifted_halton: at most 24 dimensions");
  Eigen::VectorXd shift(dim);
  for (int j = 0; j < dim; ++j) shift[j] = rng.uniform();
  Eigen::MatrixXd P(n, dim);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < dim; ++j) {
      const double v = radical_inverse(i + 1, kPrimes[j]) + shift[j];
      P(i, j) = v - std::floor(v);
    }
  return P;
}

}  // namespace prefpush::engine
