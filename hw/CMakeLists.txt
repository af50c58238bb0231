add_library(prefpush_hw STATIC
  pusher/to_string.cpp
)
target_include_directories(prefpush_hw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(prefpush_hw PUBLIC Eigen3::Eigen prefpush_random PRIVATE prefpush_warnings)
