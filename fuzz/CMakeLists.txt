# libFuzzer targets for every file loader and parser (ADIT_BUILD_FUZZERS=ON, clang only);
# tools/scripts/run_fuzzers.sh builds them in build/fuzz and runs each for a bounded time
# on a copy of fuzz/corpus/<target>.
#
# The loaders are compiled a second time here, into adit_fuzz_loaders, with coverage
# instrumentation (-fsanitize=fuzzer-no-link) and ASan/UBSan; the rest of the build stays
# uninstrumented.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ADIT_BUILD_FUZZERS needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()

set(ADIT_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)

add_library(adit_fuzz_loaders STATIC
  ${PROJECT_SOURCE_DIR}/platform/file_bytes.cpp
  ${PROJECT_SOURCE_DIR}/platform/atomic_file.cpp
  ${PROJECT_SOURCE_DIR}/platform/read_limits.cpp
  ${PROJECT_SOURCE_DIR}/platform/printable.cpp
  ${PROJECT_SOURCE_DIR}/platform/json_io.cpp
  ${PROJECT_SOURCE_DIR}/platform/npy.cpp
  ${PROJECT_SOURCE_DIR}/platform/image_io.cpp
  ${PROJECT_SOURCE_DIR}/platform/map_server.cpp
  ${PROJECT_SOURCE_DIR}/platform/movingai.cpp
  ${PROJECT_SOURCE_DIR}/platform/scan_file.cpp
  ${PROJECT_SOURCE_DIR}/platform/config_file.cpp
  ${PROJECT_SOURCE_DIR}/platform/carmen_log.cpp)
target_include_directories(adit_fuzz_loaders PUBLIC ${PROJECT_SOURCE_DIR})
# The libraries (toml++ header-only, yaml-cpp's Debian build) are not instrumented: the
# fuzzers cover adit's use of them, and yaml-cpp's own code through its results.
target_link_libraries(adit_fuzz_loaders PUBLIC adit::memory nlohmann_json::nlohmann_json
  PRIVATE PNG::PNG adit::tomlplusplus adit::yaml_cpp)
target_compile_options(adit_fuzz_loaders PRIVATE -fsanitize=fuzzer-no-link ${ADIT_FUZZ_SANITIZERS})
adit_set_warnings(adit_fuzz_loaders)

# The vehicle interface's checks and conversions of DDS samples (platform/vehicle/).
target_sources(adit_fuzz_loaders PRIVATE
  ${PROJECT_SOURCE_DIR}/platform/vehicle/input_check.cpp
  ${PROJECT_SOURCE_DIR}/platform/vehicle/scan_model.cpp
  ${PROJECT_SOURCE_DIR}/platform/vehicle/pose_history.cpp
  ${PROJECT_SOURCE_DIR}/platform/vehicle/setpoint.cpp)
target_link_libraries(adit_fuzz_loaders PUBLIC Eigen3::Eigen)

set(ADIT_FUZZ_TARGETS
  fuzz_npy fuzz_map_server_yaml fuzz_pgm fuzz_png fuzz_movingai_map fuzz_movingai_3dmap
  fuzz_movingai_scen fuzz_scan_file fuzz_config fuzz_carmen fuzz_vehicle_sample)
foreach(target IN LISTS ADIT_FUZZ_TARGETS)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE adit_fuzz_loaders)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${ADIT_FUZZ_SANITIZERS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer ${ADIT_FUZZ_SANITIZERS})
  adit_set_warnings(${target})
endforeach()
add_custom_target(adit_fuzzers DEPENDS ${ADIT_FUZZ_TARGETS})
