# adit_bench: every bench/*_bench.cpp in one Google Benchmark program.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
if(bench_sources)
  add_executable(adit_bench ${bench_sources})
  target_link_libraries(adit_bench PRIVATE adit::runtime adit::stages adit::platform_io
    adit::platform_rt adit::sim benchmark::benchmark benchmark::benchmark_main)
  adit_set_warnings(adit_bench)
endif()
