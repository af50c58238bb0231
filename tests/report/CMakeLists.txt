# tests of server/report/: axes and tick labels against their closed forms, and the analysis and
# bench reports drawn from JSON read back pixel by pixel (svg_reader.hpp).
prefpush_test(test_report LABEL unit SOURCES test_axes.cpp test_analysis_report.cpp
  test_bench_report.cpp LIBS prefpush_report pugixml::pugixml)
target_compile_definitions(test_report PRIVATE
  PREFPUSH_REPORT_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
