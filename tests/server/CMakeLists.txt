# tests of server/
# Unit: store, auth, points, the REST API in process (httplib::Client against a server on a free
# loopback port, a fake backend). Slow: the real binary as a child process (SIGKILL and restart,
# bad flags), the oracle script, 20 concurrent voters, every registered method through the API.
prefpush_test(test_server_store LABEL unit SOURCES test_store.cpp LIBS prefpush_server)
prefpush_test(test_server_api LABEL unit SOURCES test_api.cpp LIBS prefpush_server)
prefpush_test(test_server_process LABEL slow SOURCES test_process.cpp LIBS prefpush_server)
target_compile_definitions(test_server_process PRIVATE
  PREFPUSH_BINARY="$<TARGET_FILE:prefpush>"
  PREFPUSH_ORACLE_SCRIPT="${PROJECT_SOURCE_DIR}/server/scripts/prefpush_oracle.py")
add_dependencies(test_server_process prefpush)
prefpush_test(test_server_concurrency LABEL slow SOURCES test_concurrency.cpp LIBS prefpush_server)
prefpush_test(test_server_group_commit LABEL unit SOURCES test_group_commit.cpp LIBS prefpush_server)
prefpush_test(test_server_lifecycle LABEL unit SOURCES test_lifecycle.cpp LIBS prefpush_server)
# The HTTP layer (issue 9, items 11-14): protocol details and static files (unit); slow sockets,
# event-stream caps and the listen backlog (slow: each waits for request deadlines).
prefpush_test(test_server_http_protocol LABEL unit SOURCES test_http_protocol.cpp LIBS prefpush_server)
prefpush_test(test_server_http_static LABEL unit SOURCES test_http_static.cpp LIBS prefpush_server ZLIB::ZLIB)
prefpush_test(test_server_http_limits LABEL slow SOURCES test_http_limits.cpp LIBS prefpush_server)
prefpush_test(test_server_http_access_log LABEL slow SOURCES test_http_access_log.cpp LIBS prefpush_server)
target_compile_definitions(test_server_http_access_log PRIVATE PREFPUSH_BINARY="$<TARGET_FILE:prefpush>")
add_dependencies(test_server_http_access_log prefpush)
prefpush_test(test_server_services LABEL unit SOURCES test_services.cpp LIBS prefpush_server)
prefpush_test(test_server_events LABEL unit SOURCES test_events.cpp LIBS prefpush_server)
# Issue 12: the analysis routes (consistency, fitted and learned costs, BO, several experts).
prefpush_test(test_server_analysis_api LABEL unit SOURCES test_analysis_api.cpp LIBS prefpush_server)
# Issue 12, item 8: the lexicographic simulated expert; learned against fitted linear cost.
prefpush_test(test_server_analysis LABEL unit SOURCES test_analysis_expert.cpp LIBS prefpush_server)
prefpush_test(test_server_analysis_heldout LABEL slow SOURCES test_analysis_heldout.cpp
              LIBS prefpush_server)
# Backend robot through the API on the loopback fakes in process (each push aborted early).
prefpush_test(test_server_robot_api LABEL unit SOURCES test_robot_api.cpp LIBS prefpush_server)
# Backend robot with the real binary: serve --fake-rig + the oracle, the reference runner, bad
# rig files (pushes in real time through the fakes: slow).
prefpush_test(test_server_robot_process LABEL slow SOURCES test_robot_process.cpp LIBS prefpush_server)
target_compile_definitions(test_server_robot_process PRIVATE
  PREFPUSH_BINARY="$<TARGET_FILE:prefpush>"
  PREFPUSH_ORACLE_SCRIPT="${PROJECT_SOURCE_DIR}/server/scripts/prefpush_oracle.py")
add_dependencies(test_server_robot_process prefpush)
