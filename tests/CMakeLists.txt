# One GoogleTest executable per tests/*_test.cpp. Files named *_stress_test.cpp and the
# executor test carry the label "concurrency": the tsan preset builds and runs only those. Everything links the non-DDS libraries;
# DDS tests live in tests/dds/.
# Label "host_only": tests that need the build machine itself (SCHED_FIFO and real-time
# timing, RouDi, scipy, long soaks); tools/scripts/cross_aarch64.sh runs the rest under
# qemu-user with `ctest -LE host_only`.
# Label "qemu_slow": unit tests that pass under qemu-user but take minutes there (qemu runs
# them 10-20x slower than the build machine): the lock-free queue stress runs and the
# closed-loop flights. The CI stage (test preset cross-aarch64-fast) leaves them out; a
# plain tools/scripts/cross_aarch64.sh runs them. movingai_test's optimal-length sets
# (minutes each under qemu) are left out by name there, its loader tests stay in.
set(adit_host_only_tests executor_test rt_thread_test esdt_scipy_test profile_soak_test)
set(adit_qemu_slow_tests spsc_queue_stress_test closed_loop_test sim_closed_loop_test)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  set(labels unit)
  if(name MATCHES "_stress_test$" OR name STREQUAL "executor_test")
    set(labels concurrency)
  endif()
  # One label per test (gtest_discover_tests splits a list): "unit_host_only",
  # "concurrency_host_only" and "concurrency_qemu_slow" still match the label regexes
  # "unit", "concurrency", "host_only" and "qemu_slow".
  if(name IN_LIST adit_host_only_tests)
    set(labels ${labels}_host_only)
  endif()
  if(name IN_LIST adit_qemu_slow_tests)
    set(labels ${labels}_qemu_slow)
  endif()
  # Under qemu the 3D Moving AI sets take 5-10 min each (about 30 s natively).
  set(timeout 300)
  if(CMAKE_CROSSCOMPILING AND name STREQUAL "movingai_test")
    set(timeout 1800)
  endif()
  adit_test(${name} SOURCES ${source}
    DEPS adit::cli adit::runtime adit::stages adit::platform_io adit::platform_rt adit::sim
    LABELS ${labels} TIMEOUT ${timeout})
  add_dependencies(${name} adit)
endforeach()
if(ADIT_WITH_DDS)
  add_subdirectory(dds)
endif()
# Issue 17's malformed, oversized and hostile inputs, re-run against the adit program: exit
# codes, one printable line, no partial output, peak RSS < 100 MB on the oversized ones,
# interrupts, and every JSON output parsed with duplicate-key detection.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME malformed_inputs
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/malformed_inputs.py --adit $<TARGET_FILE:adit>)
set_tests_properties(malformed_inputs PROPERTIES LABELS unit_host_only TIMEOUT 300)
# Issue 15's stage costs on flown frames: the script runs a short flight and prints its table.
add_test(NAME stage_costs_script
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/../tools/scripts/stage_costs.py
          --adit $<TARGET_FILE:adit> --worlds small --maps none --resolutions 0.1 --max-time 10)
set_tests_properties(stage_costs_script PROPERTIES LABELS unit_host_only TIMEOUT 120
                     PASS_REGULAR_EXPRESSION "worst p99 by stage: map small")
# The ROS 2 type hashes in adit's QoS tables: the algorithm reproduces the standard types'
# published hashes, and every adit and PX4 type's hash is in platform/dds.
add_test(NAME ros_type_hashes
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/../tools/scripts/ros_type_hash.py
          --check-sources ${CMAKE_CURRENT_SOURCE_DIR}/../platform/dds)
set_tests_properties(ros_type_hashes PROPERTIES LABELS unit TIMEOUT 60)
# Issue 14's two-process loop (adit vehicle + adit run --source dds) on DDS domains 161-162:
# the small mine explored across two processes (PX4 topics with a 40 Hz scanner here; ROS
# topics at 10 Hz in vehicle_loop_secure below, the same loop with DDS Security on), and
# two namespaces at once. `tests/scripts/vehicle_loop.py --case single` is the open ROS
# loop by hand (2 min; left out of CI, which runs it secured).
if(ADIT_WITH_DDS)
  add_test(NAME vehicle_loop_two_namespaces
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/vehicle_loop.py
            --adit $<TARGET_FILE:adit> --case two-namespaces --domain 161 --max-time 25)
  add_test(NAME vehicle_loop_px4_40hz
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/vehicle_loop.py
            --adit $<TARGET_FILE:adit> --case single --px4 --scan-hz 40 --domain 162 --max-time 300)
  # Issue 18: the same loop with DDS Security (a keystore made by adit keys init in the
  # test's temporary directory), domain 176.
  add_test(NAME vehicle_loop_secure
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/vehicle_loop.py
            --adit $<TARGET_FILE:adit> --case single --make-keys --domain 176 --max-time 300)
  set_tests_properties(vehicle_loop_two_namespaces vehicle_loop_px4_40hz vehicle_loop_secure
    PROPERTIES LABELS dds_host_only TIMEOUT 600)
  # Issue 18's DDS Security across processes (tests/scripts/security_cases.py), domains
  # 171..174: who hears whom with --security, and bad keystore files.
  foreach(case telemetry other-ca fake-vehicle bad-files)
    string(REPLACE "-" "_" name ${case})
    list(FIND "telemetry;other-ca;fake-vehicle;bad-files" ${case} index)
    math(EXPR domain "171 + ${index}")
    add_test(NAME security_${name}
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/security_cases.py
              --adit $<TARGET_FILE:adit> --case ${case} --domain ${domain})
    set_tests_properties(security_${name} PROPERTIES LABELS dds TIMEOUT 60)
  endforeach()
  # The two that run whole planners with their real-time threads (four processes in
  # fake_vehicle) run alone, so as not to load the other two-process loops into no_pose
  # rejections (their checks are strict: nothing rejected).
  set_tests_properties(security_fake_vehicle vehicle_loop_secure PROPERTIES RUN_SERIAL TRUE)
endif()
