#pragma once
// Vectors as JSON arrays of numbers, for the serialisers of this folder and the bench JSON.
#include <Eigen/Dense>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace prefpush::engine::json_vectors {

inline nlohmann::json array_of(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

// Reads an array of finite numbers (of `size` entries, when size >= 0); errors name `field`.
inline Eigen::VectorXd vector_from(const nlohmann::json& j, const std::string& field,
                                   Eigen::Index size = -1) {
  if (!j.is_array() || (size >= 0 && static_cast<Eigen::Index>(j.size()) != size))
    throw std::invalid_argument(field + ": must be an array of " +
                                (size >= 0 ? std::to_string(size) + " " : std::string()) +
                                "numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number() || !std::isfinite(j[i].get<double>()))
      throw std::invalid_argument(field + "[" + std::to_string(i) + "]: must be a finite number");
    v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  return v;
}

}  // namespace prefpush::engine::json_vectors
