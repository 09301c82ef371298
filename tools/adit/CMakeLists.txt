# adit::cli: the commands of the `adit` program (everything but main.cpp), a library so
# that tests link the code they test instead of compiling its sources a second time.
file(GLOB adit_cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM adit_cli_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# The DDS side of `adit vehicle` (sim_dds_*.cpp) only when Cyclone DDS is there.
if(NOT TARGET adit::platform_dds)
  list(FILTER adit_cli_sources EXCLUDE REGEX "/sim_dds_[^/]*\\.cpp$")
endif()
adit_library(cli SOURCES ${adit_cli_sources}
  DEPS adit::runtime adit::stages adit::platform_io adit::platform_rt adit::sim)
if(TARGET adit::platform_dds)
  target_link_libraries(adit_cli PUBLIC adit::platform_dds)
  target_compile_definitions(adit_cli PUBLIC ADIT_WITH_DDS=1)
endif()

add_executable(adit main.cpp)
# adit::alloc_counter: heap allocations on the RT threads are counted and reported.
target_link_libraries(adit PRIVATE adit::cli adit::alloc_counter)
adit_set_warnings(adit)
