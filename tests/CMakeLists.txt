# One GoogleTest executable per tests/*_test.cpp. Files named *_stress_test.cpp and the
# executor test carry the label "concurrency": the tsan preset builds and runs only those. Everything links the non-DDS libraries;
# DDS tests live in tests/dds/.
# Label "host_only": tests that need the build machine itself (SCHED_FIFO and real-time
# timing, RouDi, scipy, long soaks; alloc_free_test: its malloc hooks hang under
# qemu-user at the first thread start); tools/scripts/cross_aarch64.sh runs the rest under
# qemu-user with `ctest -LE host_only`.
set(adit_host_only_tests executor_test rt_thread_test esdt_scipy_test profile_soak_test
    alloc_free_test)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  set(labels unit)
  if(name MATCHES "_stress_test$" OR name STREQUAL "executor_test")
    set(labels concurrency)
  endif()
  # One label per test (gtest_discover_tests splits a list): "unit_host_only" and
  # "concurrency_host_only" still match the label regexes "unit", "concurrency" and
  # "host_only".
  if(name IN_LIST adit_host_only_tests)
    set(labels ${labels}_host_only)
  endif()
  adit_test(${name} SOURCES ${source}
    DEPS adit::runtime adit::stages adit::platform_io adit::platform_rt adit::sim
    LABELS ${labels})
  add_dependencies(${name} adit)
endforeach()
if(ADIT_WITH_DDS)
  add_subdirectory(dds)
endif()
