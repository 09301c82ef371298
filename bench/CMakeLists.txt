# adit_bench: every bench/*_bench.cpp in one Google Benchmark program.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(bench_sources)
  add_executable(adit_bench ${bench_sources})
  target_link_libraries(adit_bench PRIVATE adit::runtime adit::stages adit::platform_io
    adit::platform_rt adit::sim benchmark::benchmark benchmark::benchmark_main)
  adit_expose_headers(adit_bench PRIVATE bench)
  adit_set_warnings(adit_bench)
  # Where the Moving AI data is when ADIT_SHARED_DATA_DIR is unset (astar_vs_bgl_bench):
  # the team's shared data next to the source tree.
  target_compile_definitions(adit_bench PRIVATE
    ADIT_DEFAULT_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endif()
