# HTML reports (bench, analysis): self-contained pages with inline SVG charts, drawn from JSON.
add_library(prefpush_report STATIC
  report/text.cpp
  report/scale.cpp
  report/chart_frame.cpp
  report/xy_chart.cpp
  report/bar_chart.cpp
  report/html_page.cpp
  report/bench_report.cpp
  report/analysis_charts.cpp
  report/analysis_report.cpp
)
target_include_directories(prefpush_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(prefpush_report PUBLIC nlohmann_json::nlohmann_json PRIVATE prefpush_warnings)

# Command-line front end: one file per subcommand.
add_library(prefpush_cli STATIC
  cli/usage_error.cpp
  cli/simulate_command.cpp
  cli/bench_command.cpp
  cli/bench/bench_runner.cpp
  cli/serve_command.cpp
  cli/analyse_command.cpp
  cli/runner_command.cpp
  cli/rig_option.cpp
)
target_include_directories(prefpush_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(prefpush_cli PUBLIC prefpush_engine prefpush_engine_json prefpush_hw
                                   prefpush_report nlohmann_json::nlohmann_json Threads::Threads
                                   PRIVATE prefpush_strict_json prefpush_warnings)

add_executable(prefpush cli/main.cpp)
target_link_libraries(prefpush PRIVATE prefpush_cli prefpush_warnings)

# The HTTP server: store (SQLite), backends, campaign services and worker, HTTP routes, the app. Migrations and the
# OpenAPI document are embedded into the binary at configure time.
find_package(OpenSSL REQUIRED)
include(${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake)
file(GLOB prefpush_migrations CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/store/migrations/*.sql)
list(SORT prefpush_migrations)
set(prefpush_generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
embed_text_files(OUT ${prefpush_generated}/store/migrations_embedded.hpp
                 NAMESPACE prefpush::store ARRAY kEmbeddedMigrations FILES ${prefpush_migrations})
embed_text_files(OUT ${prefpush_generated}/http/openapi_embedded.hpp
                 NAMESPACE prefpush::http ARRAY kEmbeddedOpenApi
                 FILES ${CMAKE_CURRENT_SOURCE_DIR}/http/openapi.json)

add_library(prefpush_server STATIC
  store/db.cpp
  store/group_commit.cpp
  store/migrations.cpp
  store/repo.cpp
  store/store.cpp
  json/trajectory_json.cpp
  backends/registry.cpp
  backends/none_backend.cpp
  backends/sim_backend_entry.cpp
  backends/robot_backend_entry.cpp
  campaign/events.cpp
  campaign/worker.cpp
  campaign/tokens.cpp
  campaign/context.cpp
  campaign/requests.cpp
  campaign/read_model.cpp
  campaign/experts.cpp
  campaign/campaigns.cpp
  campaign/duels.cpp
  campaign/votes.cpp
  campaign/experiments.cpp
  campaign/insight.cpp
  campaign/analysis.cpp
  analysis/consistency.cpp
  analysis/cost_models.cpp
  analysis/experts_agreement.cpp
  analysis/bo_on_learned.cpp
  analysis/simulated_expert.cpp
  analysis/campaign_analysis.cpp
  http/analysis_view.cpp
  campaign/cell.cpp
  campaign/proposer.cpp
  campaign/services.cpp
  http/openapi.cpp
  http/request_parsing.cpp
  http/views.cpp
  http/router.cpp
  http/event_stream.cpp
  http/routes.cpp
  http/http_server.cpp
  app.cpp
  http/access_log.cpp
  http/bearer.cpp
  http/guarded_server.cpp
  http/limits.cpp
  http/protocol.cpp
  http/static_files.cpp
)
target_include_directories(prefpush_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${prefpush_generated})
target_link_libraries(prefpush_server PUBLIC prefpush_engine prefpush_engine_json prefpush_hw prefpush_robot
                                      prefpush_strict_json nlohmann_json::nlohmann_json SQLite::SQLite3
                                      PkgConfig::HTTPLIB OpenSSL::SSL OpenSSL::Crypto
                                      Threads::Threads
                                      PRIVATE prefpush_warnings spdlog::spdlog ZLIB::ZLIB)
target_link_libraries(prefpush_cli PUBLIC prefpush_server)

target_compile_definitions(prefpush_cli PRIVATE PREFPUSH_SOURCE_WEB_DIR="${PROJECT_SOURCE_DIR}/web")

# In a unity build (PREFPUSH_UNITY) this file stays alone: it defines a type with a member of
# internal linkage, which GCC accepts only in the main file.
set_source_files_properties(http/static_files.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
