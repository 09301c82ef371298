#include "tools/adit/soak_verdict.h"

#include <algorithm>
#include <iterator>
#include <set>

namespace adit::cli {
namespace {

bool every_hits(uint32_t every, uint64_t frame) { return every != 0 && (frame + 1) % every == 0; }

std::string list_some(const std::vector<uint64_t>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < 8; ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  if (v.size() > 8) s += ", ... (" + std::to_string(v.size()) + " in all)";
  return s;
}

// Elements of a not in b (both sorted).
std::vector<uint64_t> minus(const std::vector<uint64_t>& a, const std::vector<uint64_t>& b) {
  std::vector<uint64_t> out;
  std::set_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

}  // namespace

std::vector<uint64_t> expected_bad_frames(const SoakPlan& plan, uint64_t frames) {
  std::vector<uint64_t> out;
  for (uint64_t f = 0; f < frames; ++f) {
    if (every_hits(plan.bad_scan_every, f) || every_hits(plan.bad_map_every, f)) out.push_back(f);
  }
  return out;
}

std::vector<uint64_t> expected_miss_frames(const SoakPlan& plan, uint64_t frames) {
  std::vector<uint64_t> out;
  for (uint64_t f = 0; f < frames; ++f) {
    if (every_hits(plan.bad_scan_every, f) || every_hits(plan.bad_map_every, f)) continue;
    for (const OverrunInjection& o : plan.overruns) {
      if (o.breaks_deadline && o.fault.hits(f)) {
        out.push_back(f);
        break;
      }
    }
  }
  return out;
}

SoakVerdict judge_soak(const SoakPlan& plan, const SoakFacts& f) {
  SoakVerdict v;
  auto fail = [&](const std::string& why) { v.reasons.push_back(why); };

  if (!f.child_started) fail("adit run did not start");
  else if (f.child_exit_code != 0) fail("adit run exited with status " + std::to_string(f.child_exit_code));
  if (!f.summary_read) {
    fail("no run summary to check");
  } else {
    if (f.completed + f.misses + f.drops + f.bad != f.frames) {
      fail("frames " + std::to_string(f.frames) + " != completed + misses + drops + bad (" +
           std::to_string(f.completed + f.misses + f.drops + f.bad) + ")");
    }
    if (f.frames < plan.min_frames) {
      fail("only " + std::to_string(f.frames) + " frames released, expected at least " +
           std::to_string(plan.min_frames));
    }
    const std::vector<uint64_t> want_bad = expected_bad_frames(plan, f.frames);
    const std::vector<uint64_t> want_miss = expected_miss_frames(plan, f.frames);
    v.expected_bad = want_bad.size();
    v.expected_misses = want_miss.size();
    if (f.trace_read) {
      std::vector<uint64_t> misses = f.miss_frames, bad = f.bad_frames;
      std::sort(misses.begin(), misses.end());
      std::sort(bad.begin(), bad.end());
      const std::vector<uint64_t> unexplained = minus(misses, want_miss);
      const std::vector<uint64_t> missing = minus(want_miss, misses);
      v.unexplained_misses = unexplained.size();
      v.missing_misses = missing.size();
      if (!unexplained.empty()) fail("unexplained misses at frames " + list_some(unexplained));
      if (!missing.empty()) fail("injected deadline-breaking overruns did not miss at frames " + list_some(missing));
      const std::vector<uint64_t> extra_bad = minus(bad, want_bad), lost_bad = minus(want_bad, bad);
      if (!extra_bad.empty()) fail("bad frames nothing corrupted: " + list_some(extra_bad));
      if (!lost_bad.empty()) fail("corrupted frames not counted as bad: " + list_some(lost_bad));
      if (!f.drop_frames.empty()) fail("dropped frames " + list_some(f.drop_frames));
      if (misses.size() != f.misses || bad.size() != f.bad || f.drop_frames.size() != f.drops) {
        fail("the trace and the summary disagree (trace misses/drops/bad " +
             std::to_string(misses.size()) + "/" + std::to_string(f.drop_frames.size()) + "/" +
             std::to_string(bad.size()) + ", summary " + std::to_string(f.misses) + "/" +
             std::to_string(f.drops) + "/" + std::to_string(f.bad) + ")");
      }
    } else {
      v.unexplained_misses = f.misses > v.expected_misses ? f.misses - v.expected_misses : 0;
      v.missing_misses = v.expected_misses > f.misses ? v.expected_misses - f.misses : 0;
      if (f.misses != v.expected_misses) {
        fail("misses " + std::to_string(f.misses) + ", the injection explains " + std::to_string(v.expected_misses));
      }
      if (f.bad != v.expected_bad) {
        fail("bad " + std::to_string(f.bad) + ", the injection corrupted " + std::to_string(v.expected_bad));
      }
    }
    if (f.drops != 0 && !f.trace_read) fail("drops " + std::to_string(f.drops) + " (none expected)");
    if (!f.alloc_counting) fail("heap allocations were not counted (allocation hooks not linked)");
    else if (f.heap_allocs_after_start != 0) {
      fail("heap allocations after start: " + std::to_string(f.heap_allocs_after_start));
    }
  }
  if (!f.rss_known) {
    fail("RSS at start and end unknown");
  } else if (f.rss_kb_end - f.rss_kb_start >= plan.max_rss_growth_kb) {
    fail("RSS grew by " + std::to_string(f.rss_kb_end - f.rss_kb_start) + " kB (limit " +
         std::to_string(plan.max_rss_growth_kb) + " kB)");
  }
  for (const FaultRecord& r : f.faults) {
    if (r.survived) ++v.faults_survived;
    else fail("fault not survived: " + r.what + (r.detail.empty() ? "" : " (" + r.detail + ")"));
  }
  v.pass = v.reasons.empty();
  return v;
}

}  // namespace adit::cli
