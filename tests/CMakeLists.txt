include(GoogleTest)

# prefpush_test(<name> LABEL unit|slow SOURCES ... LIBS ...): one GoogleTest program, its tests
# discovered by CTest and labelled.
function(prefpush_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main prefpush_warnings)
  gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
  set_property(GLOBAL APPEND PROPERTY PREFPUSH_TESTS_${T_LABEL} ${name})
endfunction()

# Unit tests carry the label "unit" (also run under the sanitizers); slower statistical or
# end-to-end tests carry "slow" (normal build only).
add_subdirectory(engine)
add_subdirectory(hw)
add_subdirectory(server)
find_package(pugixml REQUIRED)  # the report tests read the charts' SVG back
add_subdirectory(report)
add_subdirectory(cli)
if(PREFPUSH_BENCHMARKS)
  add_subdirectory(bench)
endif()

# `unit_tests` builds only the unit programs: the sanitizer stage of CI needs no more.
get_property(unit_programs GLOBAL PROPERTY PREFPUSH_TESTS_unit)
add_custom_target(unit_tests DEPENDS ${unit_programs})
