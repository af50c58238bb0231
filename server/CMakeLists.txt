# Command-line front end: one file per subcommand.
add_library(prefpush_cli STATIC
  cli/simulate_command.cpp
  cli/bench_command.cpp
  cli/serve_command.cpp
)
target_include_directories(prefpush_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(prefpush_cli PUBLIC prefpush_engine prefpush_engine_json prefpush_hw
                                   nlohmann_json::nlohmann_json Threads::Threads
                                   PRIVATE prefpush_warnings)

add_executable(prefpush cli/main.cpp)
target_link_libraries(prefpush PRIVATE prefpush_cli prefpush_warnings)
