#include "cli/rig_option.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "cli/input_files.hpp"
#include "robot/rig_config_json.hpp"

namespace prefpush::cli {

std::unique_ptr<backends::RobotBackendEntry> make_robot(const std::optional<std::string>& rig_file,
                                                        bool fake, bool auto_reset) {
  std::optional<hw::robot::RigConfig> rig;
  bool file_sets_reset = false;
  if (rig_file) {
    const std::string text = read_input_file(*rig_file, "--rig");
    try {
      rig = hw::robot::parse_rig_config(text);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--rig " + *rig_file + ": " + e.what());
    }
    file_sets_reset = text.find("\"require_reset_confirmation\"") != std::string::npos;
  }
  if (!fake && !rig) return nullptr;
  hw::PusherParams params;
  params.noise_enabled = false;  // the cell's noise is the real one
  try {
    if (!fake) return std::make_unique<backends::RobotBackendEntry>(params, *rig);
    hw::robot::RigConfig r = rig ? *rig : backends::fake_cell_rig();
    if (auto_reset && !file_sets_reset) r.require_reset_confirmation = false;
    return backends::RobotBackendEntry::with_fakes(params, r);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(fake ? "--fake-rig: " : "--rig: ") + e.what());
  }
}

std::string describe_robot(const backends::RobotBackendEntry& robot,
                           const std::optional<std::string>& rig_file, bool fake) {
  const auto& r = robot.rig();
  std::string where = "NatNet " + r.natnet_server + ":" + std::to_string(r.natnet_command_port);
  if (!fake) where += ", RSI port " + std::to_string(r.rsi_port);
  std::string s = fake ? "loopback fakes" : "the rig of " + rig_file.value_or("?");
  if (fake && rig_file) s += " (limits and transforms of " + *rig_file + ")";
  return s + ", " + where +
         (r.require_reset_confirmation ? ", resets confirmed by the operator"
                                       : ", block reset before every push");
}

}  // namespace prefpush::cli
