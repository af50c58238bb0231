#include "serialise/learned_cost_json.hpp"

#include <cmath>
#include <initializer_list>
#include <stdexcept>

#include "serialise/json_vectors.hpp"
#include "serialise/optimizer_json.hpp"

namespace prefpush::engine {
namespace {
using json_vectors::array_of;
using json_vectors::vector_from;
using nlohmann::json;

const json& field(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key))
    throw std::invalid_argument(std::string("learned cost: ") + key + ": missing");
  return j.at(key);
}

// A key the format does not have is an edit that does nothing (a "scale" of "cost" was read as
// the latent scale it is not, a CLI review found): refused by name, as rig files and options are.
void only_keys(const json& j, std::initializer_list<const char*> keys, const std::string& where) {
  if (!j.is_object()) return;  // field() says what is missing
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool known = false;
    for (const char* k : keys) known = known || it.key() == k;
    if (!known)
      throw std::invalid_argument("learned cost: " + where + "unknown field '" + it.key() + "'");
  }
}

}  // namespace

json to_json(const LearnedCost& c) {
  json comps = json::array();
  for (const auto& x : c.comparisons())
    comps.push_back(
        {{"a", array_of(x.a)}, {"b", array_of(x.b)}, {"outcome", to_string(x.outcome)}});
  const Kernel& k = c.kernel();
  return {{"format", kLearnedCostFormat},
          {"space", space_to_json(c.space())},
          {"kernel",
           {{"type", k.type == KernelType::se ? "se" : "matern52"},
            {"lengthscales", array_of(k.lengthscales)},
            {"outputscale", k.outputscale}}},
          {"tie_threshold", c.configured_threshold()},
          {"scale", "latent"},
          {"comparisons", comps}};
}

LearnedCost learned_cost_from_json(const json& j) {
  only_keys(j, {"format", "space", "kernel", "tie_threshold", "scale", "comparisons"}, "");
  if (j.contains("scale") && j["scale"] != "latent")
    throw std::invalid_argument("learned cost: scale: must be \"latent\" (the model's own scale)");
  const json& format = field(j, "format");
  if (!format.is_string() || format.get<std::string>() != kLearnedCostFormat)
    throw std::invalid_argument(std::string("learned cost: format: must be \"") +
                                kLearnedCostFormat + "\"");
  Space space;
  try {
    space = space_from_json(field(j, "space"));
    space.check();
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("learned cost: space: ") + e.what());
  }
  // Bounds a fit never leaves by far: a file outside them is edited or damaged (lengthscales of
  // 1e-300 or 1e300 made the cost 0 everywhere, an unbounded width non-finite unit coordinates).
  for (const auto& p : space.params)
    if (!std::isfinite(p.high - p.low))
      throw std::invalid_argument("learned cost: space: " + p.name + ": its width is not finite");
  const Eigen::Index d = space.dim();
  const json& kj = field(j, "kernel");
  only_keys(kj, {"type", "lengthscales", "outputscale"}, "kernel: ");
  Kernel k;
  try {
    k.type = kernel_type_from_string(field(kj, "type").get<std::string>());
  } catch (const std::exception&) {
    throw std::invalid_argument("learned cost: kernel.type: \"se\" or \"matern52\"");
  }
  k.lengthscales = vector_from(field(kj, "lengthscales"), "kernel.lengthscales", d);
  const json& os = field(kj, "outputscale");
  if (!os.is_number() || !(os.get<double>() > 0) || !(os.get<double>() <= 1e5))
    throw std::invalid_argument("learned cost: kernel.outputscale: must be in (0, 1e5]");
  k.outputscale = os.get<double>();
  if (!(k.lengthscales.array() >= 1e-3).all() || !(k.lengthscales.array() <= 1e3).all())
    throw std::invalid_argument(
        "learned cost: kernel.lengthscales: must be in [1e-3, 1e3] (of the box)");
  const json& tt = field(j, "tie_threshold");
  if (!tt.is_number() || !(tt.get<double>() > 0) || !(tt.get<double>() < 5))
    throw std::invalid_argument("learned cost: tie_threshold: must be in (0, 5)");
  const json& cj = field(j, "comparisons");
  if (!cj.is_array() || cj.empty())
    throw std::invalid_argument("learned cost: comparisons: a non-empty array");
  std::vector<Comparison> comps;
  for (const auto& c : cj) {
    only_keys(c, {"a", "b", "outcome"}, "comparisons: ");
    Comparison x;
    x.a = vector_from(field(c, "a"), "comparisons.a", d);
    x.b = vector_from(field(c, "b"), "comparisons.b", d);
    for (const Eigen::VectorXd* v : {&x.a, &x.b})
      for (Eigen::Index i = 0; i < d; ++i) {
        const auto& p = space.params[static_cast<std::size_t>(i)];
        const double slack = 1e-9 * (p.high - p.low);
        if (!((*v)[i] >= p.low - slack && (*v)[i] <= p.high + slack))
          throw std::invalid_argument("learned cost: comparisons: a point outside the space (" +
                                      p.name + ")");
      }
    try {
      x.outcome = outcome_from_string(field(c, "outcome").get<std::string>());
    } catch (const std::exception&) {
      throw std::invalid_argument("learned cost: comparisons.outcome: a_better, b_better or tie");
    }
    comps.push_back(std::move(x));
  }
  return LearnedCost(std::move(space), std::move(comps), std::move(k), tt.get<double>());
}

}  // namespace prefpush::engine
