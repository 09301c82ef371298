# Threads, clocks, scheduling, memory locking, allocation counting.
adit_glob_library(platform_rt DEPS adit::memory Threads::Threads)
# The allocation hooks, opted into by linking adit::alloc_counter.
add_subdirectory(alloc_counter)
