# DDS telemetry tests (label "dds"). Each test uses its own DDS domain (101..130), so that
# tests running at the same time never see each other's samples.
add_executable(adit_dds_test_peer dds_test_peer.cpp)
target_link_libraries(adit_dds_test_peer PRIVATE adit::platform_dds)
adit_set_warnings(adit_dds_test_peer)

adit_test(dds_window_stats_test SOURCES dds_window_stats_test.cpp
  DEPS adit::platform_dds LABELS dds)

adit_test(dds_telemetry_test SOURCES dds_telemetry_test.cpp
  DEPS adit::platform_dds adit::memory LABELS dds)
target_compile_definitions(dds_telemetry_test PRIVATE
  ADIT_DDS_TEST_PEER="$<TARGET_FILE:adit_dds_test_peer>")
add_dependencies(dds_telemetry_test adit adit_dds_test_peer)

# The vehicle interface's planner side against a test publisher (domains 140..149).
adit_test(vehicle_link_test SOURCES vehicle_link_test.cpp
  DEPS adit::platform_dds adit::platform_rt LABELS dds)

# The vehicle interface's wire format (bytes read back raw with dds_takecdr) and QoS.
adit_test(vehicle_wire_test SOURCES vehicle_wire_test.cpp
  DEPS adit::platform_dds LABELS dds TIMEOUT 60)

# `adit vehicle` as a process against a throwaway planner played by the test.
adit_test(vehicle_process_test SOURCES vehicle_process_test.cpp
  DEPS adit::platform_dds adit::platform_vehicle LABELS dds TIMEOUT 120)
add_dependencies(vehicle_process_test adit)

# DDS Security (issue 18), domains 170..179: the keystore, per-role permissions and the
# checks of damaged files in one process (170); who hears whom across processes in
# tests/scripts/security_cases.py (171..175).
adit_test(dds_security_test SOURCES security_test.cpp
  DEPS adit::platform_dds LABELS dds TIMEOUT 60)
