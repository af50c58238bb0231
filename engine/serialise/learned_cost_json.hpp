#pragma once
// JSON form of a frozen learned cost (model/learned_cost.hpp): the space, the comparisons, the
// kernel hyperparameters and the tie threshold. The posterior is rebuilt on load from these, so a
// saved cost evaluates to the same numbers (doubles round-trip exactly).
#include <nlohmann/json.hpp>

#include "model/learned_cost.hpp"

namespace prefpush::engine {

inline constexpr const char* kLearnedCostFormat = "prefpush-learned-cost/1";

nlohmann::json to_json(const LearnedCost& c);
// Throws std::invalid_argument naming the field on malformed input.
LearnedCost learned_cost_from_json(const nlohmann::json& j);

}  // namespace prefpush::engine
