cmake_minimum_required(VERSION 3.25)
# C is needed because idlc emits C99 sources for the DDS telemetry types.
project(adit VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ADIT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (on in CI)" OFF)
option(ADIT_SANITIZE_ADDRESS "Build with AddressSanitizer and UBSan" OFF)
option(ADIT_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)
option(ADIT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ADIT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(ADIT_WITH_DDS "Build the Cyclone DDS telemetry (platform/dds, adit monitor)" ON)
option(ADIT_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only; tools/scripts/run_fuzzers.sh)" OFF)
option(ADIT_CORE_ONLY "Build only memory/ and stages/ with their tests: no DDS, no platform, no tools (preset core)" OFF)
set(ADIT_SHARED_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data" CACHE PATH
    "External reference data (Moving AI, CARMEN, map_server); tests skip when it is missing")

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AditWarnings)
include(AditSanitizers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The core alone: the storage and the algorithms build and pass their tests with nothing
# but Eigen and GoogleTest. Only the allocation counter (one source, no dependency) comes
# along, for the stages' zero-allocation tests. This proves the layering: a stage that
# reached for threads, files or DDS would not build here.
if(ADIT_CORE_ONLY)
  add_subdirectory(memory)
  add_subdirectory(stages)
  add_library(adit_core_alloc_counter STATIC platform/rt/alloc_counter.cpp)
  add_library(adit::core_alloc_counter ALIAS adit_core_alloc_counter)
  adit_expose_headers(adit_core_alloc_counter PUBLIC platform/rt)
  adit_set_warnings(adit_core_alloc_counter)
  if(ADIT_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    include(GoogleTest)
    add_subdirectory(tests/core)
  endif()
  return()
endif()

find_package(Threads REQUIRED)
find_package(PNG REQUIRED)
# JSON, TOML and YAML through libraries (README, "Libraries and why"). nlohmann-json and
# toml++ are header-only (toml++ in its header-only mode, so the cross build needs no arm64
# copy); yaml-cpp is compiled: the cross build links the arm64 runtime library
# (libyaml-cpp0.7:arm64) with the host's headers, because libyaml-cpp-dev cannot be
# installed for two architectures at once.
find_package(nlohmann_json 3.10 REQUIRED)
find_path(ADIT_TOMLPLUSPLUS_INCLUDE_DIR toml++/toml.h REQUIRED)
add_library(adit_tomlplusplus INTERFACE)
add_library(adit::tomlplusplus ALIAS adit_tomlplusplus)
target_include_directories(adit_tomlplusplus SYSTEM INTERFACE ${ADIT_TOMLPLUSPLUS_INCLUDE_DIR})
target_compile_definitions(adit_tomlplusplus INTERFACE TOML_HEADER_ONLY=1 TOML_EXCEPTIONS=0)
find_package(yaml-cpp 0.7 QUIET)
add_library(adit_yaml_cpp INTERFACE)
add_library(adit::yaml_cpp ALIAS adit_yaml_cpp)
if(TARGET yaml-cpp)
  target_link_libraries(adit_yaml_cpp INTERFACE yaml-cpp)
else()
  find_path(ADIT_YAML_CPP_INCLUDE_DIR yaml-cpp/yaml.h REQUIRED)
  find_library(ADIT_YAML_CPP_LIBRARY NAMES yaml-cpp libyaml-cpp.so.0.7 REQUIRED)
  target_include_directories(adit_yaml_cpp SYSTEM INTERFACE ${ADIT_YAML_CPP_INCLUDE_DIR})
  target_link_libraries(adit_yaml_cpp INTERFACE ${ADIT_YAML_CPP_LIBRARY})
endif()
if(ADIT_WITH_DDS)
  find_package(CycloneDDS 0.10 REQUIRED)
endif()

add_subdirectory(memory)
add_subdirectory(stages)
add_subdirectory(platform)
add_subdirectory(runtime)
add_subdirectory(tools)

if(ADIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(ADIT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(ADIT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
