# The executor: release thread, stage threads, deadline accounting, statistics.
adit_glob_library(runtime DEPS adit::stages adit::platform_rt adit::memory nlohmann_json::nlohmann_json)
