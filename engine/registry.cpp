// Method names -> strategies. The one list of methods the engine knows.
#include <algorithm>
#include <stdexcept>
#include <utility>

#include "strategy/bo_ei_strategy.hpp"
#include "strategy/duel_sampling_strategies.hpp"
#include "strategy/ep_muc_strategy.hpp"
#include "strategy/eubo_strategy.hpp"
#include "strategy/hallucination_strategies.hpp"
#include "strategy/la_ei_strategy.hpp"
#include "strategy/random_strategy.hpp"
#include "strategy/strategy.hpp"

namespace prefpush::engine {
namespace {

template <class T>
std::unique_ptr<Strategy> make() {
  return std::make_unique<T>();
}

const std::vector<std::pair<std::string, StrategyFactory>>& registry() {
  static const std::vector<std::pair<std::string, StrategyFactory>> methods = {
      {"random", &make<RandomStrategy>},    {"bo-ei", &make<BoEiStrategy>},
      {"la-ei", &make<LaEiStrategy>},       {"ep-muc", &make<EpMucStrategy>},
      {"eubo", &make<EuboStrategy>},        {"duel-ts", &make<DuelTsStrategy>},
      {"duel-ucb", &make<DuelUcbStrategy>}, {"eiig", &make<EiigStrategy>},
      {"hb-ei", &make<HbEiStrategy>},       {"hb-ucb", &make<HbUcbStrategy>},
  };
  return methods;
}

}  // namespace

std::unique_ptr<Strategy> make_strategy(const std::string& method) {
  for (const auto& [name, factory] : registry())
    if (name == method) return factory();
  std::string known;
  for (const auto& [name, factory] : registry()) known += (known.empty() ? "" : ", ") + name;
  throw std::invalid_argument("method: unknown method '" + method + "' (known: " + known + ")");
}

std::vector<std::string> method_names() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : registry()) names.push_back(name);
  return names;
}

bool is_method(const std::string& name) {
  const auto names = method_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

bool uses_costs(const std::string& name) {
  return name == "bo-ei";
}

}  // namespace prefpush::engine
