# adit::alloc_counter: replaced operator new/malloc that count allocations. An OBJECT
# library so the hooks are always linked in; link it into a program at most once, and
# never into a program whose own code includes platform/rt/alloc_hooks.inc.
add_library(adit_alloc_counter OBJECT hooks.cpp)
add_library(adit::alloc_counter ALIAS adit_alloc_counter)
target_link_libraries(adit_alloc_counter PUBLIC adit::platform_rt)
adit_set_warnings(adit_alloc_counter)
