#pragma once
// Standard test functions for minimisation on their usual domains, with their known minima.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace prefpush::engine {

struct TestFunction {
  std::string name;
  Space space;     // usual domain
  double minimum;  // known global minimum value
  std::vector<Eigen::VectorXd> minimisers;
  double (*f)(const Eigen::VectorXd&);
};

// forrester, branin, hartmann3, hartmann6, ackley4, levy4 (the tuning set), rosenbrock4, camel,
// styblinski3, styblinski6, griewank6, goldstein, shekel4, michalewicz2 (kept out of tuning;
// the last three were added only to judge issue 11's defaults). Throws std::invalid_argument
// otherwise.
const TestFunction& test_function(const std::string& name);
std::vector<std::string> test_function_names();

}  // namespace prefpush::engine
