#include "platform/proc_stats.h"

#include <dirent.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "platform/json_io.h"

namespace adit {
namespace {

// /proc files report size 0: read until end of file.
bool read_text(const std::string& path, std::string& out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  out.clear();
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.append(buf, n);
  const bool ok = std::ferror(f) == 0;
  std::fclose(f);
  return ok;
}

int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}


uint64_t minus(uint64_t end, uint64_t start) { return end > start ? end - start : 0; }

}  // namespace

bool parse_stat_line(const std::string& text, uint64_t& minflt, uint64_t& majflt,
                     uint64_t& utime_ticks, uint64_t& stime_ticks) {
  const std::size_t close = text.rfind(')');
  if (close == std::string::npos) return false;
  std::istringstream in(text.substr(close + 1));
  // Tokens after ')': 0 state, 1 ppid, 2 pgrp, 3 session, 4 tty_nr, 5 tpgid, 6 flags,
  // 7 minflt, 8 cminflt, 9 majflt, 10 cmajflt, 11 utime, 12 stime (proc(5) fields 3..15).
  std::string token;
  uint64_t v[13] = {};
  for (int i = 0; i < 13; ++i) {
    if (!(in >> token)) return false;
    if (i == 0) continue;
    char* end = nullptr;
    const long long parsed = std::strtoll(token.c_str(), &end, 10);
    if (end == token.c_str() || *end != '\0') return false;
    v[i] = parsed < 0 ? 0 : static_cast<uint64_t>(parsed);
  }
  minflt = v[7];
  majflt = v[9];
  utime_ticks = v[11];
  stime_ticks = v[12];
  return true;
}

bool parse_status_field(const std::string& text, const char* key, uint64_t& value) {
  const std::string needle = std::string(key) + ":";
  std::size_t pos = 0;
  while ((pos = text.find(needle, pos)) != std::string::npos) {
    if (pos == 0 || text[pos - 1] == '\n') {
      const char* p = text.c_str() + pos + needle.size();
      while (*p == ' ' || *p == '\t') ++p;
      char* end = nullptr;
      const unsigned long long parsed = std::strtoull(p, &end, 10);
      if (end == p) return false;
      value = parsed;
      return true;
    }
    pos += needle.size();
  }
  return false;
}

ProcessSnapshot take_snapshot(int pid) {
  ProcessSnapshot s;
  s.pid = pid > 0 ? pid : static_cast<int>(getpid());
  s.taken_ns = mono_ns();
  const std::string base = "/proc/" + std::to_string(s.pid);
  std::string status, stat;
  if (!read_text(base + "/status", status) || !read_text(base + "/stat", stat)) {
    s.error = base + ": cannot read status/stat (no such process?)";
    return s;
  }
  uint64_t ut = 0, st = 0;
  // Kernel threads have none of these: they stay 0.
  parse_status_field(status, "VmRSS", s.rss_kb);
  parse_status_field(status, "RssAnon", s.rss_anon_kb);
  parse_status_field(status, "RssShmem", s.rss_shmem_kb);
  if (!parse_stat_line(stat, s.minor_faults, s.major_faults, ut, st)) {
    s.error = base + "/stat: unexpected format";
    return s;
  }
  const long hz = sysconf(_SC_CLK_TCK);
  const double tick_s = hz > 0 ? 1.0 / static_cast<double>(hz) : 0.01;

  DIR* dir = opendir((base + "/task").c_str());
  if (dir == nullptr) {
    s.error = base + "/task: cannot open";
    return s;
  }
  while (const dirent* e = readdir(dir)) {
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    const std::string task = base + "/task/" + e->d_name;
    ThreadStats t;
    t.tid = std::atoi(e->d_name);
    std::string tstat, tstatus, comm;
    // A thread may exit between readdir and the reads: leave it out.
    if (!read_text(task + "/stat", tstat) || !read_text(task + "/status", tstatus) ||
        !read_text(task + "/comm", comm)) {
      continue;
    }
    uint64_t mn = 0, mj = 0, tut = 0, tst = 0;
    if (!parse_stat_line(tstat, mn, mj, tut, tst)) continue;
    while (!comm.empty() && (comm.back() == '\n' || comm.back() == '\r')) comm.pop_back();
    t.name = comm;
    t.cpu_s = static_cast<double>(tut + tst) * tick_s;
    parse_status_field(tstatus, "voluntary_ctxt_switches", t.voluntary_ctxt_switches);
    parse_status_field(tstatus, "nonvoluntary_ctxt_switches", t.involuntary_ctxt_switches);
    s.threads.push_back(std::move(t));
  }
  closedir(dir);
  std::sort(s.threads.begin(), s.threads.end(),
            [](const ThreadStats& a, const ThreadStats& b) { return a.tid < b.tid; });
  s.ok = true;
  return s;
}

double cpu_steal_s(int cpu) {
  std::string text;
  if (!read_text("/proc/stat", text)) return -1.0;
  const std::string key = cpu < 0 ? "cpu " : "cpu" + std::to_string(cpu) + " ";
  std::size_t pos = 0;
  while ((pos = text.find(key, pos)) != std::string::npos && pos != 0 && text[pos - 1] != '\n') ++pos;
  if (pos == std::string::npos) return -1.0;
  // cpuN user nice system idle iowait irq softirq steal ...
  std::istringstream in(text.substr(pos + key.size(), 200));
  uint64_t v[8] = {};
  for (uint64_t& x : v) {
    if (!(in >> x)) return -1.0;
  }
  const long hz = sysconf(_SC_CLK_TCK);
  return static_cast<double>(v[7]) / static_cast<double>(hz > 0 ? hz : 100);
}

std::string to_json(const ProcessSnapshot& start, const ProcessSnapshot& end) {
  if (!start.ok || !end.ok) return json_text(Json{{"error", !start.ok ? start.error : end.error}});
  Json j;
  j["pid"] = end.pid;
  j["rss_kb_start"] = start.rss_kb;
  j["rss_kb_end"] = end.rss_kb;
  j["rss_growth_kb"] = static_cast<int64_t>(end.rss_kb) - static_cast<int64_t>(start.rss_kb);
  j["rss_anon_kb_start"] = start.rss_anon_kb;
  j["rss_anon_kb_end"] = end.rss_anon_kb;
  j["rss_shmem_kb_start"] = start.rss_shmem_kb;
  j["rss_shmem_kb_end"] = end.rss_shmem_kb;
  j["minor_faults_after_start"] = minus(end.minor_faults, start.minor_faults);
  j["major_faults_after_start"] = minus(end.major_faults, start.major_faults);
  j["seconds_between"] = static_cast<double>(end.taken_ns - start.taken_ns) * 1e-9;
  Json threads = Json::array();
  for (const ThreadStats& t : end.threads) {
    const ThreadStats* before = nullptr;
    for (const ThreadStats& b : start.threads) {
      if (b.tid == t.tid) before = &b;
    }
    const double cpu_after = before ? std::max(0.0, t.cpu_s - before->cpu_s) : t.cpu_s;
    const uint64_t vol_after = before ? minus(t.voluntary_ctxt_switches, before->voluntary_ctxt_switches)
                                      : t.voluntary_ctxt_switches;
    const uint64_t inv_after = before ? minus(t.involuntary_ctxt_switches, before->involuntary_ctxt_switches)
                                      : t.involuntary_ctxt_switches;
    threads.push_back(Json{{"name", t.name},
                           {"tid", t.tid},
                           {"cpu_s", t.cpu_s},
                           {"cpu_s_after_start", cpu_after},
                           {"voluntary_ctxt_switches", t.voluntary_ctxt_switches},
                           {"involuntary_ctxt_switches", t.involuntary_ctxt_switches},
                           {"voluntary_after_start", vol_after},
                           {"involuntary_after_start", inv_after}});
  }
  j["threads"] = threads;
  return json_text(j);
}

}  // namespace adit
