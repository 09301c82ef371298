# File loaders and writers (no middleware). OS edges live in rt/, Cyclone DDS in dds/.
adit_glob_library(platform_io DEPS adit::memory nlohmann_json::nlohmann_json
  PRIVATE_DEPS PNG::PNG adit::tomlplusplus adit::yaml_cpp)
add_subdirectory(rt)
add_subdirectory(vehicle)
if(ADIT_WITH_DDS)
  add_subdirectory(dds)
endif()
