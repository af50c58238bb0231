# One Google Benchmark program per file bench_*.cpp; built, never run by ctest (timings are
# measured by hand or by .ci/bench, not asserted in tests).
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
# The server load benchmark is a plain HTTP client program with other libraries (below).
list(FILTER bench_sources EXCLUDE REGEX "bench_(server_load|http_limits)\\.cpp$")
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE prefpush_engine prefpush_hw benchmark::benchmark prefpush_warnings)
  if(name STREQUAL "bench_rsi")
    target_link_libraries(${name} PRIVATE prefpush_robot)
  endif()
endforeach()

add_executable(bench_server_load bench_server_load.cpp)
target_link_libraries(bench_server_load PRIVATE prefpush_server prefpush_warnings)

# The HTTP-layer bounds (slow sockets, event streams, listen backlog): a bounded loopback program.
add_executable(bench_http_limits bench_http_limits.cpp)
target_link_libraries(bench_http_limits PRIVATE prefpush_server prefpush_warnings)
