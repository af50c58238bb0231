#pragma once
// Rig configuration file (JSON) <-> RigConfig. The JSON library stays inside the .cpp. Every key
// is optional (defaults of RigConfig); an unknown key, a wrong type or a value failing check()
// is an std::invalid_argument naming the key.
#include <string>

#include "robot/rig_config.hpp"

namespace prefpush::hw::robot {

RigConfig parse_rig_config(const std::string& json_text);
std::string rig_config_to_json(const RigConfig& rig);

}  // namespace prefpush::hw::robot
