cmake_minimum_required(VERSION 3.25)
project(prefpush VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PREFPUSH_WERROR "Treat warnings in project code as errors (CI)" OFF)
option(PREFPUSH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PREFPUSH_UNITY "Compile each library in batches of files (unity build): CI's faster build" OFF)
option(PREFPUSH_BENCHMARKS "Build the Google Benchmark programs in tests/bench" ON)

# Every dependency comes from Debian 12 packages; nothing is vendored or downloaded.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# NLopt with its C++ API: Debian ships two CMake configs (C and C++); pkg-config picks the C++ one.
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(ZLIB REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(spdlog 1.10 REQUIRED)
find_package(GTest REQUIRED)
if(PREFPUSH_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Warning flags for project targets only (not for third-party headers, which are SYSTEM).
add_library(prefpush_warnings INTERFACE)
# -Wrestrict is off: GCC 12 reports false positives inside libstdc++'s std::string at -O3
# (GCC bug 105329), e.g. for "x" + std::to_string(i). Clang (the sanitizer build of CI) warns of
# string literals over the standard's 65,536-character minimum: the embedded OpenAPI document is
# one, and both compilers take it.
target_compile_options(prefpush_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
                       $<$<CXX_COMPILER_ID:Clang>:-Wno-overlength-strings>)
if(PREFPUSH_WERROR)
  target_compile_options(prefpush_warnings INTERFACE -Werror)
endif()
if(PREFPUSH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(engine)
add_subdirectory(hw)
add_subdirectory(server)
# A server file spends most of its compile time parsing the project's own headers; a batch of
# twelve parses them once. The libraries only: test programs are single files, and their fixtures
# in anonymous namespaces would trip -Wsubobject-linkage inside a batch.
if(PREFPUSH_UNITY)
  set_target_properties(prefpush_engine prefpush_engine_json prefpush_hw prefpush_robot
                        prefpush_server prefpush_cli prefpush_report
                        PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 12)
endif()

enable_testing()
add_subdirectory(tests)
