#include "serialise/optimizer_json.hpp"

#include <cstdint>
#include <limits>
#include <stdexcept>

#include "serialise/json_vectors.hpp"

namespace prefpush::engine {
namespace {
using json_vectors::array_of;
using json_vectors::vector_from;
using nlohmann::json;

template <class T>
T get(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key)) throw std::invalid_argument(where + "." + key + ": missing");
  try {
    return j.at(key).get<T>();
  } catch (const json::exception&) {
    throw std::invalid_argument(where + "." + key + ": has the wrong type");
  }
}

// Reads an optional option field of the right JSON type into `out`.
template <class T>
void read_opt(const json& j, const char* key, T& out) {
  if (!j.contains(key)) return;
  const json& v = j.at(key);
  if constexpr (std::is_same_v<T, std::string>) {
    if (!v.is_string())
      throw std::invalid_argument(std::string("options.") + key + ": must be a string");
  } else if constexpr (std::is_integral_v<T>) {
    if (!v.is_number_integer())
      throw std::invalid_argument(std::string("options.") + key + ": must be an integer");
    // get<int> of a larger integer wraps modulo 2^32 (4294967298 became 2): refuse it.
    const bool fits = v.is_number_unsigned()
                          ? v.get<std::uint64_t>() <= std::uint64_t(std::numeric_limits<T>::max())
                          : v.get<std::int64_t>() >= std::numeric_limits<T>::min() &&
                                v.get<std::int64_t>() <= std::numeric_limits<T>::max();
    if (!fits)
      throw std::invalid_argument(std::string("options.") + key + " = " + v.dump() +
                                  ": out of range");
  } else {
    if (!v.is_number())
      throw std::invalid_argument(std::string("options.") + key + ": must be a number");
  }
  out = v.get<T>();
}
}  // namespace

json options_to_json(const MethodOptions& o) {
  return json{{"initial_random_duels", o.initial_random_duels},
              {"initial_design", o.initial_design},
              {"kernel", o.kernel},
              {"tie_threshold", o.tie_threshold},
              {"refit_every", o.refit_every},
              {"refit_every_late", o.refit_every_late},
              {"refit_late_after", o.refit_late_after},
              {"hyper_starts", o.hyper_starts},
              {"face_margin", o.face_margin},
              {"fixed_outputscale", o.fixed_outputscale},
              {"raw_samples", o.raw_samples},
              {"restarts", o.restarts},
              {"eubo_posterior", o.eubo_posterior},
              {"eubo_first_point", o.eubo_first_point},
              {"ucb_quantile", o.ucb_quantile},
              {"ucb_beta_sqrt", o.ucb_beta_sqrt},
              {"eiig_kappa", o.eiig_kappa},
              {"sampler", o.sampler},
              {"mcmc_burnin", o.mcmc_burnin},
              {"mcmc_samples", o.mcmc_samples},
              {"mcmc_thin", o.mcmc_thin},
              {"rff_features", o.rff_features}};
}

MethodOptions options_from_json(const json& j, MethodOptions o) {
  if (!j.is_object()) throw std::invalid_argument("options: must be an object");
  const json known = options_to_json(o);
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.contains(it.key()))
      throw std::invalid_argument("options." + it.key() + ": unknown option");
  read_opt(j, "initial_random_duels", o.initial_random_duels);
  read_opt(j, "initial_design", o.initial_design);
  read_opt(j, "kernel", o.kernel);
  read_opt(j, "tie_threshold", o.tie_threshold);
  read_opt(j, "refit_every", o.refit_every);
  read_opt(j, "refit_every_late", o.refit_every_late);
  read_opt(j, "refit_late_after", o.refit_late_after);
  read_opt(j, "hyper_starts", o.hyper_starts);
  read_opt(j, "face_margin", o.face_margin);
  read_opt(j, "fixed_outputscale", o.fixed_outputscale);
  read_opt(j, "raw_samples", o.raw_samples);
  read_opt(j, "restarts", o.restarts);
  read_opt(j, "eubo_posterior", o.eubo_posterior);
  read_opt(j, "eubo_first_point", o.eubo_first_point);
  read_opt(j, "ucb_quantile", o.ucb_quantile);
  read_opt(j, "ucb_beta_sqrt", o.ucb_beta_sqrt);
  read_opt(j, "eiig_kappa", o.eiig_kappa);
  read_opt(j, "sampler", o.sampler);
  read_opt(j, "mcmc_burnin", o.mcmc_burnin);
  read_opt(j, "mcmc_samples", o.mcmc_samples);
  read_opt(j, "mcmc_thin", o.mcmc_thin);
  read_opt(j, "rff_features", o.rff_features);
  o.check();
  return o;
}

json space_to_json(const Space& s) {
  json a = json::array();
  for (const auto& p : s.params)
    a.push_back({{"name", p.name}, {"low", p.low}, {"high", p.high}, {"unit", p.unit}});
  return a;
}

Space space_from_json(const json& j) {
  if (!j.is_array()) throw std::invalid_argument("space: must be an array of parameters");
  Space s;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string where = "space[" + std::to_string(i) + "]";
    const json& p = j[i];
    if (!p.is_object()) throw std::invalid_argument(where + ": must be an object");
    Parameter q;
    q.name = get<std::string>(p, "name", where);
    q.low = get<double>(p, "low", where);
    q.high = get<double>(p, "high", where);
    q.unit = p.contains("unit") ? get<std::string>(p, "unit", where) : "";
    s.params.push_back(q);
  }
  s.check();
  return s;
}

json to_json(const OptimizerState& s) {
  json comps = json::array();
  for (const auto& c : s.comparisons)
    comps.push_back(
        {{"a", array_of(c.a)}, {"b", array_of(c.b)}, {"outcome", to_string(c.outcome)}});
  json costs = json::array();
  for (const auto& c : s.costs) costs.push_back({{"x", array_of(c.x)}, {"cost", c.cost}});
  return json{{"version", 1},
              {"space", space_to_json(s.space)},
              {"method", s.method},
              {"options", options_to_json(s.options)},
              {"seed", s.seed},
              {"comparisons", comps},
              {"costs", costs},
              {"duels_proposed", s.duels_proposed},
              {"lengthscales", array_of(s.lengthscales)},
              {"outputscale", s.outputscale},
              {"hyper_fitted_at", s.hyper_fitted_at},
              {"latent_warm", array_of(s.latent_warm)},
              {"chain_state", array_of(s.chain_state)},
              {"incumbent", array_of(s.incumbent)}};
}

OptimizerState state_from_json(const json& j) {
  if (!j.is_object()) throw std::invalid_argument("state: must be an object");
  if (get<int>(j, "version", "state") != 1)
    throw std::invalid_argument("state.version: unsupported");
  OptimizerState s;
  s.space = space_from_json(j.at("space"));
  s.method = get<std::string>(j, "method", "state");
  s.options = options_from_json(j.at("options"));
  s.seed = get<std::uint64_t>(j, "seed", "state");
  for (const auto& c : j.at("comparisons"))
    s.comparisons.push_back(
        Comparison{vector_from(c.at("a"), "comparisons.a"), vector_from(c.at("b"), "comparisons.b"),
                   outcome_from_string(get<std::string>(c, "outcome", "comparisons"))});
  for (const auto& c : j.at("costs"))
    s.costs.push_back(
        CostObservation{vector_from(c.at("x"), "costs.x"), get<double>(c, "cost", "costs")});
  s.duels_proposed = get<int>(j, "duels_proposed", "state");
  s.lengthscales = vector_from(j.at("lengthscales"), "lengthscales");
  s.outputscale = get<double>(j, "outputscale", "state");
  s.hyper_fitted_at = get<int>(j, "hyper_fitted_at", "state");
  s.latent_warm = vector_from(j.at("latent_warm"), "latent_warm");
  s.chain_state = vector_from(j.at("chain_state"), "chain_state");
  s.incumbent = vector_from(j.at("incumbent"), "incumbent");
  return s;
}

}  // namespace prefpush::engine
