file(GLOB adit_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(adit ${adit_cli_sources})
# adit::alloc_counter: heap allocations on the RT threads are counted and reported.
target_link_libraries(adit PRIVATE adit::runtime adit::stages adit::platform_io adit::platform_rt adit::sim
  adit::alloc_counter)
if(TARGET adit::platform_dds)
  target_link_libraries(adit PRIVATE adit::platform_dds)
  target_compile_definitions(adit PRIVATE ADIT_WITH_DDS=1)
endif()
adit_set_warnings(adit)
