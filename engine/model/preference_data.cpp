#include "model/preference_data.hpp"

namespace prefpush::engine {

Eigen::MatrixXd PreferenceData::difference_matrix() const {
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(comparisons(), points());
  for (int k = 0; k < comparisons(); ++k) {
    D(k, first[k]) += 1.0;
    D(k, second[k]) -= 1.0;
  }
  return D;
}

PreferenceData make_preference_data(const std::vector<Comparison>& comparisons, const Space& space,
                                    double atol) {
  PreferenceData data;
  std::vector<Eigen::VectorXd> points;
  auto index_of = [&](const Eigen::VectorXd& x) {
    const Eigen::VectorXd u = space.to_unit(x);
    for (std::size_t i = 0; i < points.size(); ++i)
      if ((points[i] - u).cwiseAbs().maxCoeff() < atol) return static_cast<int>(i);
    points.push_back(u);
    return static_cast<int>(points.size() - 1);
  };
  for (const auto& c : comparisons) {
    const int a = index_of(c.a);
    const int b = index_of(c.b);
    if (a == b) continue;  // a point compared with itself carries no information
    data.first.push_back(a);
    data.second.push_back(b);
    data.outcome.push_back(c.outcome);
  }
  data.X.resize(static_cast<Eigen::Index>(points.size()), space.dim());
  for (std::size_t i = 0; i < points.size(); ++i)
    data.X.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  return data;
}

}  // namespace prefpush::engine
