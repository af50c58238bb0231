# tests of cli/: the built prefpush binary is run as a child process, and the bench protocol.
prefpush_test(test_cli_simulate LABEL unit SOURCES test_simulate_cli.cpp
  LIBS prefpush_hw nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_simulate PRIVATE PREFPUSH_BINARY="$<TARGET_FILE:prefpush>")
add_dependencies(test_cli_simulate prefpush)
prefpush_test(test_cli_bench LABEL slow SOURCES test_bench_cli.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_bench PRIVATE PREFPUSH_BINARY="$<TARGET_FILE:prefpush>")
add_dependencies(test_cli_bench prefpush)
prefpush_test(test_regret_against_random LABEL slow SOURCES test_regret_against_random.cpp
  LIBS prefpush_cli)
prefpush_test(test_bench_faces LABEL unit SOURCES test_bench_faces.cpp LIBS prefpush_cli)
prefpush_test(test_cli_help LABEL unit SOURCES test_help_cli.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_help PRIVATE PREFPUSH_BINARY="$<TARGET_FILE:prefpush>")
add_dependencies(test_cli_help prefpush)
# The HTML reports read back: the charts' pixels against the JSON they were drawn from.
prefpush_test(test_cli_report LABEL unit SOURCES test_report_cli.cpp
  LIBS nlohmann_json::nlohmann_json pugixml::pugixml)
target_include_directories(test_cli_report PRIVATE ${PROJECT_SOURCE_DIR}/tests/report)
target_compile_definitions(test_cli_report PRIVATE PREFPUSH_BINARY="$<TARGET_FILE:prefpush>")
add_dependencies(test_cli_report prefpush)
prefpush_test(test_cli_analyse LABEL unit SOURCES test_analyse_cli.cpp LIBS prefpush_server)
target_compile_definitions(test_cli_analyse PRIVATE PREFPUSH_BINARY="$<TARGET_FILE:prefpush>")
add_dependencies(test_cli_analyse prefpush)
prefpush_test(test_cli_analyse_report LABEL unit SOURCES test_analyse_report_cli.cpp
  LIBS prefpush_server pugixml::pugixml)
target_compile_definitions(test_cli_analyse_report PRIVATE PREFPUSH_BINARY="$<TARGET_FILE:prefpush>")
add_dependencies(test_cli_analyse_report prefpush)
# The CLI's output files: spellings of one file, and writes that leave no truncated file.
prefpush_test(test_cli_output_files LABEL unit SOURCES test_output_files.cpp LIBS prefpush_cli)
prefpush_test(test_cli_runner LABEL unit SOURCES test_runner_cli.cpp LIBS prefpush_server)
target_compile_definitions(test_cli_runner PRIVATE PREFPUSH_BINARY="$<TARGET_FILE:prefpush>")
add_dependencies(test_cli_runner prefpush)
