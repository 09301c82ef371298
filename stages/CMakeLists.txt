# The algorithms: no threads, no clocks, no middleware. Depends on memory/ only.
adit_glob_library(stages DEPS adit::memory)
