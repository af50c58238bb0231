#include "testfunc/test_functions.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace prefpush::engine {
namespace {
using std::cos;
using std::exp;
using std::sin;
constexpr double pi = std::numbers::pi;

double forrester(const Eigen::VectorXd& x) {
  const double v = 6 * x[0] - 2;
  return v * v * sin(12 * x[0] - 4);
}

double branin(const Eigen::VectorXd& x) {
  const double b = 5.1 / (4 * pi * pi), c = 5 / pi, t = 1 / (8 * pi);
  const double v = x[1] - b * x[0] * x[0] + c * x[0] - 6;
  return v * v + 10 * (1 - t) * cos(x[0]) + 10;
}

double hartmann(const Eigen::VectorXd& x, const double* alpha, const double* A, const double* P,
                int d) {
  double s = 0;
  for (int i = 0; i < 4; ++i) {
    double inner = 0;
    for (int j = 0; j < d; ++j)
      inner += A[i * d + j] * (x[j] - P[i * d + j]) * (x[j] - P[i * d + j]);
    s += alpha[i] * exp(-inner);
  }
  return -s;
}

constexpr double kAlpha[] = {1.0, 1.2, 3.0, 3.2};
constexpr double kA3[] = {3, 10, 30, 0.1, 10, 35, 3, 10, 30, 0.1, 10, 35};
constexpr double kP3[] = {0.3689, 0.1170, 0.2673, 0.4699,  0.4387, 0.7470,
                          0.1091, 0.8732, 0.5547, 0.03815, 0.5743, 0.8828};
constexpr double kA6[] = {10, 3,   17,  3.5, 1.7, 8, 0.05, 10, 17,   0.1, 8,   14,
                          3,  3.5, 1.7, 10,  17,  8, 17,   8,  0.05, 10,  0.1, 14};
constexpr double kP6[] = {0.1312, 0.1696, 0.5569, 0.0124, 0.8283, 0.5886, 0.2329, 0.4135,
                          0.8307, 0.3736, 0.1004, 0.9991, 0.2348, 0.1451, 0.3522, 0.2883,
                          0.3047, 0.6650, 0.4047, 0.8828, 0.8732, 0.5743, 0.1091, 0.0381};

double hartmann3(const Eigen::VectorXd& x) {
  return hartmann(x, kAlpha, kA3, kP3, 3);
}
double hartmann6(const Eigen::VectorXd& x) {
  return hartmann(x, kAlpha, kA6, kP6, 6);
}

double ackley(const Eigen::VectorXd& x) {
  const double d = static_cast<double>(x.size());
  const double s1 = x.squaredNorm() / d;
  double s2 = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) s2 += cos(2 * pi * x[i]);
  return -20 * exp(-0.2 * std::sqrt(s1)) - exp(s2 / d) + 20 + std::numbers::e;
}

double levy(const Eigen::VectorXd& x) {
  const Eigen::Index d = x.size();
  auto w = [&](Eigen::Index i) { return 1 + (x[i] - 1) / 4; };
  double s = std::pow(sin(pi * w(0)), 2);
  for (Eigen::Index i = 0; i + 1 < d; ++i)
    s += std::pow(w(i) - 1, 2) * (1 + 10 * std::pow(sin(pi * w(i) + 1), 2));
  s += std::pow(w(d - 1) - 1, 2) * (1 + std::pow(sin(2 * pi * w(d - 1)), 2));
  return s;
}

// Functions kept out of tuning, to judge defaults on shapes the tuning set lacks: a long curved
// valley (rosenbrock), two symmetric minima among saddles (six-hump camel), a separable function
// whose minimum sits near a corner (Styblinski-Tang), a bowl with a cosine ripple (Griewank, 6-D
// on [-10, 10] where the ripple matters).
double rosenbrock(const Eigen::VectorXd& x) {
  double s = 0;
  for (Eigen::Index i = 0; i + 1 < x.size(); ++i)
    s += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
  return s;
}

double six_hump_camel(const Eigen::VectorXd& x) {
  const double a = x[0], b = x[1];
  return (4 - 2.1 * a * a + a * a * a * a / 3) * a * a + a * b + (-4 + 4 * b * b) * b * b;
}

double styblinski_tang(const Eigen::VectorXd& x) {
  double s = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) s += std::pow(x[i], 4) - 16 * x[i] * x[i] + 5 * x[i];
  return s / 2;
}

double griewank(const Eigen::VectorXd& x) {
  double s = 0, p = 1;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    s += x[i] * x[i] / 4000;
    p *= cos(x[i] / std::sqrt(static_cast<double>(i + 1)));
  }
  return s - p + 1;
}

double goldstein_price(const Eigen::VectorXd& x) {
  const double a = x[0], b = x[1];
  const double u = a + b + 1, v = 2 * a - 3 * b;
  return (1 + u * u * (19 - 14 * a + 3 * a * a - 14 * b + 6 * a * b + 3 * b * b)) *
         (30 + v * v * (18 - 32 * a + 12 * a * a + 48 * b - 36 * a * b + 27 * b * b));
}

// Shekel with its ten standard wells (m = 10).
double shekel(const Eigen::VectorXd& x) {
  static constexpr double c[10] = {0.1, 0.2, 0.2, 0.4, 0.4, 0.6, 0.3, 0.7, 0.5, 0.5};
  static constexpr double a[10][4] = {{4, 4, 4, 4}, {1, 1, 1, 1},    {8, 8, 8, 8}, {6, 6, 6, 6},
                                      {3, 7, 3, 7}, {2, 9, 2, 9},    {5, 5, 3, 3}, {8, 1, 8, 1},
                                      {6, 2, 6, 2}, {7, 3.6, 7, 3.6}};
  double s = 0;
  for (int i = 0; i < 10; ++i) {
    double r = c[i];
    for (int j = 0; j < 4; ++j) r += (x[j] - a[i][j]) * (x[j] - a[i][j]);
    s -= 1.0 / r;
  }
  return s;
}

// Michalewicz with steepness m = 10: narrow valleys on a flat plateau.
double michalewicz(const Eigen::VectorXd& x) {
  double s = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    s -= std::sin(x[i]) * std::pow(std::sin(static_cast<double>(i + 1) * x[i] * x[i] / pi), 20);
  return s;
}

Space box(int d, double lo, double hi) {
  Space s;
  static const char* names[] = {"x1", "x2", "x3", "x4", "x5", "x6"};
  for (int i = 0; i < d; ++i) s.params.push_back({names[i], lo, hi, ""});
  return s;
}

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(v.size()));
  int i = 0;
  for (double e : v) x[i++] = e;
  return x;
}

const std::vector<TestFunction>& all() {
  static const std::vector<TestFunction> fns = [] {
    std::vector<TestFunction> v;
    v.push_back(
        {"forrester", box(1, 0, 1), -6.020740055767083, {vec({0.7572487593768})}, forrester});
    Space b;
    b.params = {{"x1", -5, 10, ""}, {"x2", 0, 15, ""}};
    v.push_back({"branin",
                 b,
                 0.397887357729739,
                 {vec({-pi, 12.275}), vec({pi, 2.275}), vec({9.42477796076938, 2.475})},
                 branin});
    v.push_back({"hartmann3",
                 box(3, 0, 1),
                 -3.86278214782076,
                 {vec({0.114614, 0.555649, 0.852547})},
                 hartmann3});
    v.push_back({"hartmann6",
                 box(6, 0, 1),
                 -3.32236801141551,
                 {vec({0.20168952, 0.15001069, 0.47687398, 0.27533243, 0.31165162, 0.65730054})},
                 hartmann6});
    v.push_back({"ackley4", box(4, -32.768, 32.768), 0.0, {vec({0, 0, 0, 0})}, ackley});
    v.push_back({"levy4", box(4, -10, 10), 0.0, {vec({1, 1, 1, 1})}, levy});
    v.push_back({"rosenbrock4", box(4, -5, 10), 0.0, {vec({1, 1, 1, 1})}, rosenbrock});
    Space c;
    c.params = {{"x1", -3, 3, ""}, {"x2", -2, 2, ""}};
    v.push_back(
        {"camel",
         c,
         -1.031628453489877,
         {vec({0.0898420131003, -0.7126564030207}), vec({-0.0898420131003, 0.7126564030207})},
         six_hump_camel});
    const double st = -2.903534027771178;
    v.push_back({"styblinski3",
                 box(3, -5, 5),
                 -39.16616570377142 * 3,
                 {vec({st, st, st})},
                 styblinski_tang});
    v.push_back({"styblinski6",
                 box(6, -5, 5),
                 -39.16616570377142 * 6,
                 {vec({st, st, st, st, st, st})},
                 styblinski_tang});
    v.push_back({"griewank6", box(6, -10, 10), 0.0, {vec({0, 0, 0, 0, 0, 0})}, griewank});
    v.push_back({"goldstein", box(2, -2, 2), 3.0, {vec({0, -1})}, goldstein_price});
    v.push_back({"shekel4",
                 box(4, 0, 10),
                 -10.536409816692,
                 {vec({4.000746531613, 4.000592933337, 3.999663399729, 3.999509799073})},
                 shekel});
    v.push_back({"michalewicz2",
                 box(2, 0, pi),
                 -1.801303410098554,
                 {vec({2.202905519615, 1.570796323841})},
                 michalewicz});
    return v;
  }();
  return fns;
}

}  // namespace

const TestFunction& test_function(const std::string& name) {
  for (const auto& f : all())
    if (f.name == name) return f;
  throw std::invalid_argument("unknown test function '" + name + "'");
}

std::vector<std::string> test_function_names() {
  std::vector<std::string> n;
  for (const auto& f : all()) n.push_back(f.name);
  return n;
}

}  // namespace prefpush::engine
