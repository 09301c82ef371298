# File loaders and writers (no middleware). OS edges live in rt/, Cyclone DDS in dds/.
adit_glob_library(platform_io DEPS adit::memory PRIVATE_DEPS PNG::PNG)
add_subdirectory(rt)
if(ADIT_WITH_DDS)
  add_subdirectory(dds)
endif()
