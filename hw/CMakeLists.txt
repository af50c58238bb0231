add_library(prefpush_hw STATIC
  pusher/to_string.cpp
  pusher/params.cpp
  pusher/model.cpp
  pusher/pd_law.cpp
  pusher/controller.cpp
  pusher/cost.cpp
  pusher/simulate.cpp
  backend/sim_backend.cpp
)
target_include_directories(prefpush_hw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(prefpush_hw PUBLIC Eigen3::Eigen prefpush_random PRIVATE prefpush_warnings)
# Same seed, same episode on every machine: forbid the compiler from fusing a*b+c into an FMA
# (it would on targets with FMA, e.g. aarch64), which changes the rounding of the simulation.
target_compile_options(prefpush_hw PRIVATE -ffp-contract=off)

# Robot backend (KUKA RSI + OptiTrack NatNet), its codecs, safety monitor and loopback fakes.
find_package(pugixml REQUIRED)
add_library(prefpush_robot STATIC
  robot/natnet_codec.cpp
  robot/rsi_codec.cpp
  robot/correction_shaper.cpp
  robot/rsi_server.cpp
  robot/fake_rsi_robot.cpp
  robot/rig_config.cpp
  robot/safety_monitor.cpp
  robot/pose_jump.cpp
  robot/frame_order.cpp
  robot/rig_geometry.cpp
  robot/robot_backend.cpp
  robot/fake_rig.cpp
  robot/rig_config_json.cpp
  robot/udp_socket.cpp
  robot/natnet_client.cpp
  robot/fake_natnet_server.cpp
)
target_include_directories(prefpush_robot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(prefpush_robot PUBLIC prefpush_hw Threads::Threads PRIVATE pugixml::pugixml nlohmann_json::nlohmann_json prefpush_strict_json prefpush_warnings)
