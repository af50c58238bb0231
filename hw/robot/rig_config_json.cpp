#include "robot/rig_config_json.hpp"

#include <cstdio>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "strict_json.hpp"

namespace prefpush::hw::robot {
namespace {

using nlohmann::json;

// One table of fields, used both ways, so the reader and the writer cannot drift apart.
struct Field {
  std::function<void(const json&, RigConfig&)> read;
  std::function<json(const RigConfig&)> write;
};

template <typename T>
Field plain(T RigConfig::*member) {
  return {[member](const json& j, RigConfig& r) { r.*member = j.get<T>(); },
          [member](const RigConfig& r) { return json(r.*member); }};
}

Field port(std::uint16_t RigConfig::*member) {
  return {[member](const json& j, RigConfig& r) {
            const auto v = j.get<long long>();
            if (!j.is_number_integer() || v < 0 || v > 65535)
              throw std::invalid_argument("must be an integer port 0-65535, not " + j.dump());
            r.*member = static_cast<std::uint16_t>(v);
          },
          [member](const RigConfig& r) { return json(r.*member); }};
}

Field planar(Planar RigConfig::*member) {
  return {[member](const json& j, RigConfig& r) {
            r.*member = {j.at("angle_rad").get<double>(), j.at("tx").get<double>(),
                         j.at("ty").get<double>()};
          },
          [member](const RigConfig& r) {
            const Planar& p = r.*member;
            return json{{"angle_rad", p.angle_rad}, {"tx", p.tx}, {"ty", p.ty}};
          }};
}

Field box(Box2 RigConfig::*member) {
  return {
      [member](const json& j, RigConfig& r) {
        r.*member = {j.at("x_min").get<double>(), j.at("x_max").get<double>(),
                     j.at("y_min").get<double>(), j.at("y_max").get<double>()};
      },
      [member](const RigConfig& r) {
        const Box2& b = r.*member;
        return json{{"x_min", b.x_min}, {"x_max", b.x_max}, {"y_min", b.y_min}, {"y_max", b.y_max}};
      }};
}

const std::map<std::string, Field>& fields() {
  static const std::map<std::string, Field> table = {
      {"natnet_server", plain(&RigConfig::natnet_server)},
      {"natnet_command_port", port(&RigConfig::natnet_command_port)},
      {"natnet_local_address", plain(&RigConfig::natnet_local_address)},
      {"natnet_multicast", plain(&RigConfig::natnet_multicast)},
      {"natnet_multicast_group", plain(&RigConfig::natnet_multicast_group)},
      {"natnet_data_port", port(&RigConfig::natnet_data_port)},
      {"natnet_version",
       {[](const json& j, RigConfig& r) {
          // "4.1" or "4.1.0.0"; "0" or "" = the server's own.
          const auto text = j.get<std::string>();
          int v[4] = {0, 0, 0, 0};
          if (!text.empty() &&
              std::sscanf(text.c_str(), "%d.%d.%d.%d", &v[0], &v[1], &v[2], &v[3]) < 1)
            throw std::invalid_argument("not a version");
          for (int x : v)
            if (x < 0 || x > 255) throw std::invalid_argument("version part out of range");
          r.natnet_version = {static_cast<std::uint8_t>(v[0]), static_cast<std::uint8_t>(v[1]),
                              static_cast<std::uint8_t>(v[2]), static_cast<std::uint8_t>(v[3])};
        },
        [](const RigConfig& r) { return json(r.natnet_version.str()); }}},
      {"rigid_body", plain(&RigConfig::rigid_body)},
      {"up_axis",
       {[](const json& j, RigConfig& r) {
          const auto s = j.get<std::string>();
          if (s.size() != 1) throw std::invalid_argument("must be \"y\" or \"z\"");
          r.up_axis = s[0];
        },
        [](const RigConfig& r) { return json(std::string(1, r.up_axis)); }}},
      {"rsi_listen_address", plain(&RigConfig::rsi_listen_address)},
      {"rsi_robot_address", plain(&RigConfig::rsi_robot_address)},
      {"rsi_port", port(&RigConfig::rsi_port)},
      {"sen_type", plain(&RigConfig::sen_type)},
      {"rsi_period_s", plain(&RigConfig::rsi_period_s)},
      {"rsi_timeout_cycles", plain(&RigConfig::rsi_timeout_cycles)},
      {"mocap_to_task", planar(&RigConfig::mocap_to_task)},
      {"body_yaw_offset_rad", plain(&RigConfig::body_yaw_offset_rad)},
      {"task_to_base", planar(&RigConfig::task_to_base)},
      {"block_box_cm", box(&RigConfig::block_box_cm)},
      {"pusher_box_cm", box(&RigConfig::pusher_box_cm)},
      {"v_max_mm_s", plain(&RigConfig::v_max_mm_s)},
      {"a_max_mm_s2", plain(&RigConfig::a_max_mm_s2)},
      {"command_v_max_mm_s", plain(&RigConfig::command_v_max_mm_s)},
      {"command_a_max_mm_s2", plain(&RigConfig::command_a_max_mm_s2)},
      {"stale_pose_s", plain(&RigConfig::stale_pose_s)},
      {"max_marker_error_m", plain(&RigConfig::max_marker_error_m)},
      {"max_pose_jump_mm", plain(&RigConfig::max_pose_jump_mm)},
      {"max_pose_turn_rad", plain(&RigConfig::max_pose_turn_rad)},
      {"rsi_silence_s", plain(&RigConfig::rsi_silence_s)},
      {"max_robot_delay", plain(&RigConfig::max_robot_delay)},
      {"rist_tolerance_mm", plain(&RigConfig::rist_tolerance_mm)},
      {"target_valid_s", plain(&RigConfig::target_valid_s)},
      {"hold_settle_s", plain(&RigConfig::hold_settle_s)},
      {"require_reset_confirmation", plain(&RigConfig::require_reset_confirmation)},
      {"reset_timeout_s", plain(&RigConfig::reset_timeout_s)},
      {"start_tolerance_cm", plain(&RigConfig::start_tolerance_cm)},
      {"start_tolerance_rad", plain(&RigConfig::start_tolerance_rad)},
      {"contact_tolerance_cm", plain(&RigConfig::contact_tolerance_cm)},
      {"connect_timeout_s", plain(&RigConfig::connect_timeout_s)},
  };
  return table;
}

}  // namespace

RigConfig parse_rig_config(const std::string& text) {
  json j;
  try {
    j = parse_json_refusing_duplicate_keys(text);
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string("rig config: not JSON: ") + e.what());
  } catch (const RefusedJson& e) {
    throw std::invalid_argument(std::string("rig config: ") + e.what());
  }
  if (!j.is_object()) throw std::invalid_argument("rig config: the file must hold a JSON object");
  RigConfig r;
  for (const auto& [key, value] : j.items()) {
    const auto it = fields().find(key);
    if (it == fields().end())
      throw std::invalid_argument("rig config: unknown key \"" + key + "\"");
    try {
      it->second.read(value, r);
    } catch (const std::exception& e) {
      throw std::invalid_argument("rig config: " + key + ": " + e.what());
    }
  }
  r.check();
  return r;
}

std::string rig_config_to_json(const RigConfig& r) {
  json j = json::object();
  for (const auto& [key, field] : fields()) j[key] = field.write(r);
  return j.dump(2);
}

}  // namespace prefpush::hw::robot
