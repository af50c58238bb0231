#pragma once
// Reading the JSON a report is drawn from: a missing or mistyped field is a
// std::invalid_argument that names it ("analysis JSON: designed.share is not a number").
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace prefpush::report {

class Fields {
 public:
  explicit Fields(std::string document) : doc_(std::move(document)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw std::invalid_argument(doc_ + " JSON: " + path + " " + what);
  }
  const nlohmann::json& get(const nlohmann::json& j, const std::string& key,
                            const std::string& path) const {
    if (!j.is_object()) fail(path, "is not an object");
    const auto it = j.find(key);
    if (it == j.end()) fail(path + (path.empty() ? "" : ".") + key, "is missing");
    return *it;
  }
  const nlohmann::json& array(const nlohmann::json& j, const std::string& key,
                              const std::string& path) const {
    const auto& a = get(j, key, path);
    if (!a.is_array()) fail(join(path, key), "is not an array");
    return a;
  }
  // A number; null reads as NaN (the JSON writers store NaN/inf as null).
  double number(const nlohmann::json& j, const std::string& key, const std::string& path) const {
    return as_number(get(j, key, path), join(path, key));
  }
  double number_or(const nlohmann::json& j, const std::string& key, double fallback) const {
    if (!j.is_object() || !j.contains(key)) return fallback;
    return as_number(j.at(key), key);
  }
  double as_number(const nlohmann::json& v, const std::string& path) const {
    if (v.is_null()) return NAN;
    if (!v.is_number()) fail(path, "is not a number");
    return v.get<double>();
  }
  std::vector<double> numbers(const nlohmann::json& j, const std::string& key,
                              const std::string& path) const {
    std::vector<double> out;
    const auto& a = array(j, key, path);
    for (std::size_t i = 0; i < a.size(); ++i)
      out.push_back(as_number(a[i], join(path, key) + "[" + std::to_string(i) + "]"));
    return out;
  }
  // A string, or `fallback` where the key is missing or null.
  std::string string_or(const nlohmann::json& j, const std::string& key,
                        const std::string& fallback) const {
    if (!j.is_object() || !j.contains(key) || j.at(key).is_null()) return fallback;
    if (!j.at(key).is_string()) fail(key, "is not a string");
    return j.at(key).get<std::string>();
  }
  std::string string(const nlohmann::json& j, const std::string& key,
                     const std::string& path) const {
    const auto& v = get(j, key, path);
    if (!v.is_string()) fail(join(path, key), "is not a string");
    return v.get<std::string>();
  }
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::string doc_;
};

}  // namespace prefpush::report
