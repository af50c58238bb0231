#pragma once
// JSON form of OptimizerState. Doubles are written with 17 significant digits, so
// from_json(to_json(s)) == s bit for bit and a reloaded optimiser proposes the same next duel.
#include <nlohmann/json.hpp>

#include "optimizer_state.hpp"

namespace prefpush::engine {

nlohmann::json to_json(const OptimizerState& state);
// Throws std::invalid_argument with the offending field on malformed input.
OptimizerState state_from_json(const nlohmann::json& j);

nlohmann::json options_to_json(const MethodOptions& o);
// Unknown keys are refused; missing keys keep their values in `base` (the defaults).
MethodOptions options_from_json(const nlohmann::json& j, MethodOptions base = {});

nlohmann::json space_to_json(const Space& s);
Space space_from_json(const nlohmann::json& j);

}  // namespace prefpush::engine
