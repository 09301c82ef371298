#pragma once
// Process statistics from /proc (Linux): resident memory, page faults, and per thread its
// name, CPU time and context switches. For `adit run --summary` (a snapshot after the
// executor has started and one at the end), `adit profile` and `adit soak`.
// Start-up / tool use only: allocates and reads files. Thread-safety: reentrant.
#include <cstdint>
#include <string>
#include <vector>

namespace adit {

struct ThreadStats {
  int tid = 0;
  std::string name;                    // /proc/PID/task/TID/comm (at most 15 characters)
  double cpu_s = 0.0;                  // utime + stime since the thread began (seconds)
  uint64_t voluntary_ctxt_switches = 0;
  uint64_t involuntary_ctxt_switches = 0;  // "nonvoluntary_ctxt_switches" in status
};

struct ProcessSnapshot {
  bool ok = false;       // false: the process could not be read; `error` says why
  std::string error;
  int pid = 0;
  int64_t taken_ns = 0;  // CLOCK_MONOTONIC when taken
  uint64_t rss_kb = 0;   // VmRSS of /proc/PID/status (kB)
  uint64_t rss_anon_kb = 0;   // RssAnon: private memory (heap, stacks)
  uint64_t rss_shmem_kb = 0;  // RssShmem: shared memory mapped and touched (e.g. iceoryx)
  uint64_t minor_faults = 0;  // minflt of /proc/PID/stat (all threads of the process)
  uint64_t major_faults = 0;  // majflt
  std::vector<ThreadStats> threads;  // by tid; threads that exit while being read are left out
};

// Reads /proc/PID (pid <= 0: this process). Never throws; a missing or unreadable process
// gives ok = false with the path in `error`.
ProcessSnapshot take_snapshot(int pid = 0);

// {"rss_kb_start", "rss_kb_end", "rss_growth_kb", "rss_anon_kb_start", "rss_anon_kb_end",
//  "rss_shmem_kb_start", "rss_shmem_kb_end", "minor_faults_after_start",
//  "major_faults_after_start", "threads": [{"name", "tid", "cpu_s", "cpu_s_after_start",
//  "voluntary_ctxt_switches", "involuntary_ctxt_switches", "voluntary_after_start",
//  "involuntary_after_start"}]}. Threads are those of `end`; the *_after_start figures
// subtract the same tid's figures in `start` (the whole figure when it is not there).
// Counter differences never go below 0. A snapshot with ok = false gives {"error": ...}.
std::string to_json(const ProcessSnapshot& start, const ProcessSnapshot& end);

// Steal time of one CPU (or all with cpu < 0) from /proc/stat, in seconds since boot: time
// the hypervisor ran something else while this virtual CPU wanted to run. No scheduler
// setting inside the guest avoids it, so profiles and soaks report it next to jitter.
// -1 when /proc/stat has no such CPU line.
double cpu_steal_s(int cpu);

// Parsers, exposed for the tests. Return false on text that does not have the field.
// /proc/PID/stat: fields after the last ')' (the name may hold spaces and parentheses).
bool parse_stat_line(const std::string& text, uint64_t& minflt, uint64_t& majflt,
                     uint64_t& utime_ticks, uint64_t& stime_ticks);
// "Key:\t123 kB" style line of /proc/PID/status; value is the first number after the key.
bool parse_status_field(const std::string& text, const char* key, uint64_t& value);

}  // namespace adit
