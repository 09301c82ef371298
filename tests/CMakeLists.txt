# One GoogleTest executable per tests/*_test.cpp. Files named *_stress_test.cpp and the
# executor test carry the label "concurrency": the tsan preset builds and runs only those. Everything links the non-DDS libraries;
# DDS tests live in tests/dds/.
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(source ${test_sources})
  get_filename_component(name ${source} NAME_WE)
  set(labels unit)
  if(name MATCHES "_stress_test$" OR name STREQUAL "executor_test")
    set(labels concurrency)
  endif()
  adit_test(${name} SOURCES ${source}
    DEPS adit::runtime adit::stages adit::platform_io adit::platform_rt adit::sim
    LABELS ${labels})
  add_dependencies(${name} adit)
endforeach()
if(ADIT_WITH_DDS)
  add_subdirectory(dds)
endif()
