# The tests of memory/ and stages/ alone (preset core, ADIT_CORE_ONLY): the same sources
# as in the full build, linked against adit::stages and adit::memory only (endpoint_test
# also runs the adit program, so it stays in the full build).
set(adit_core_tests
  esdt_test goal_projection_test threshold_test astar_test exploration_test
  frontier_search_test nearest_frontier_test latest_value_test latest_value_stress_test frame_ring_stress_test
  spsc_queue_stress_test occupancy_map_stress_test)
foreach(name ${adit_core_tests})
  add_executable(core_${name} ${PROJECT_SOURCE_DIR}/tests/${name}.cpp)
  target_link_libraries(core_${name} PRIVATE adit::stages adit::memory adit::core_alloc_counter
    GTest::gtest GTest::gtest_main)
  adit_set_warnings(core_${name})
  gtest_discover_tests(core_${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS core)
endforeach()
