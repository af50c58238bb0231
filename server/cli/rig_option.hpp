#pragma once
// --rig FILE / --fake-rig, shared by `serve` and `runner`: the robot cell they drive, checked
// before anything starts.
#include <memory>
#include <optional>
#include <string>

#include "backends/robot_backend_entry.hpp"

namespace prefpush::cli {

// nullptr when neither is given. A file that cannot be read or fails the rig check is an
// std::invalid_argument naming the flag and the key; a port that cannot be bound is an
// std::runtime_error. `auto_reset`: with the fakes, put the block back before every push
// (nobody confirms resets), unless the rig file sets require_reset_confirmation.
std::unique_ptr<backends::RobotBackendEntry> make_robot(const std::optional<std::string>& rig_file,
                                                        bool fake, bool auto_reset = false);

// One line for the start banner: which cell and where.
std::string describe_robot(const backends::RobotBackendEntry& robot,
                           const std::optional<std::string>& rig_file, bool fake);

}  // namespace prefpush::cli
