#pragma once
// Axes of the report charts: a linear map from data to pixels and "nice" round tick values.
#include <vector>

namespace prefpush::report {

struct LinearScale {
  double d0 = 0, d1 = 1;  // data domain
  double r0 = 0, r1 = 1;  // pixel range (r1 < r0 for a y axis: up is smaller)
  // Halves first: a domain of -1e308..1e308 has no representable width.
  double operator()(double v) const {
    const double span = d1 / 2 - d0 / 2;
    return span == 0 ? (r0 + r1) / 2 : r0 + (v / 2 - d0 / 2) / span * (r1 - r0);
  }
};

// The range of finite values seen; empty until one is included.
struct Extent {
  double lo = 0, hi = 0;
  bool empty = true;
  void include(double v);
};

// Round tick values (1, 2 or 5 times a power of ten apart) covering [lo, hi], about `target`
// of them; the first is <= lo and the last >= hi, so the domain can be widened to them. A
// degenerate or empty extent gets a unit-wide domain around its value.
std::vector<double> nice_ticks(double lo, double hi, int target = 5);

}  // namespace prefpush::report
