# Threads, clocks, scheduling, memory locking, allocation counting.
adit_glob_library(platform_rt DEPS adit::memory Threads::Threads)
