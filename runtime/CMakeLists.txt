# The executor: release thread, stage threads, deadline accounting, statistics.
adit_glob_library(runtime DEPS adit::stages adit::platform_rt adit::platform_vehicle adit::memory nlohmann_json::nlohmann_json)
