#pragma once
// Core claims: which CPUs another adit planner on this machine already runs real-time
// threads on. Each planner holds an exclusive flock on <dir>/adit-rt-cpu<N>.lock for every
// CPU its SCHED_FIFO threads are pinned to, for as long as it runs (the kernel drops the
// lock when the process dies, so a crashed planner never blocks one). Two planners on the
// same cores share their time and miss each other's deadlines: the second one is warned.
// Thread-safety: call from one control thread at start-up.
#include <string>
#include <vector>

namespace adit::rt {

// Claims every CPU of `cpus` that is free and returns those another process holds. The
// claims last until the process exits. dir: where the lock files live ("/tmp" by default;
// tests pass their own).
std::vector<int> cores_claimed_by_others(const std::vector<int>& cpus, const std::string& dir = "/tmp");

}  // namespace adit::rt
