# The simulator: worlds, vehicle, ray-cast scanner, local-map frame source. A tool around
# the planner; nothing in stages/, memory/ or runtime/ depends on it.
adit_glob_library(sim DEPS adit::memory adit::stages adit::platform_io)
