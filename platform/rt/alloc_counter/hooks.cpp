// adit::alloc_counter: the allocation hooks as an object library, for programs that opt in
// to counting by linking it (see platform/rt/alloc_counter.h).
#include "platform/rt/alloc_hooks.inc"
