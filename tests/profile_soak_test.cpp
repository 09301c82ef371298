// adit profile and adit soak: the soak's pass/fail rule on hand-made facts, the parsers of
// what they read back (trace CSV, cyclictest output, JSON), and short real runs of both
// commands (skipped with a message when `adit run` cannot run the pipeline here).
// tools/adit is a program, not a library: the sources under test are compiled in.
#include "tools/adit/child_process.h"
#include "tools/adit/json_value.h"
#include "tools/adit/run_records.h"
#include "tools/adit/soak_verdict.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "platform/image_io.h"
#include "tests/tests_support/test_support.h"

namespace adit::cli {
namespace {

// ---- soak verdict ---------------------------------------------------------------------
SoakPlan demo_plan() {
  SoakPlan p;
  p.bad_scan_every = 11;  // frames 10, 21, ...
  p.bad_map_every = 15;   // frames 14, 29, ...
  OverrunInjection fits{FaultInjection{StageId::kEndpoint, 7, 20.0}, false};
  OverrunInjection breaks{FaultInjection{StageId::kAstar, 20, 130.0}, true};  // 19, 39, 59 (bad), 79, 99
  p.overruns = {fits, breaks};
  p.min_frames = 98;
  return p;
}

// Facts of a clean 100-frame run of demo_plan(), consistent with its trace.
SoakFacts clean_facts(const SoakPlan& plan) {
  SoakFacts f;
  f.child_started = true;
  f.child_exit_code = 0;
  f.summary_read = true;
  f.frames = 100;
  f.bad_frames = expected_bad_frames(plan, 100);
  f.miss_frames = expected_miss_frames(plan, 100);
  f.bad = f.bad_frames.size();
  f.misses = f.miss_frames.size();
  f.completed = f.frames - f.bad - f.misses;
  f.alloc_counting = true;
  f.rss_known = true;
  f.rss_kb_start = 50000;
  f.rss_kb_end = 50100;
  f.trace_read = true;
  f.faults = {{"RouDi SIGKILLed", 5.0, true, ""}, {"subscriber SIGKILLed", 3.0, true, ""}};
  return f;
}

TEST(SoakVerdict, ExpectedFramesFollowTheInjectionRule) {
  const SoakPlan plan = demo_plan();
  const std::vector<uint64_t> bad = expected_bad_frames(plan, 100);
  // 10, 21, ..., 98 (9) and 14, 29, 44, 59, 74, 89 (6): 15.
  const std::vector<uint64_t> want_bad = {10, 14, 21, 29, 32, 43, 44, 54, 59, 65, 74, 76, 87, 89, 98};
  EXPECT_EQ(bad, want_bad);
  // A* +130 ms at 19, 39, 59, 79, 99; 59 is bad (counted as bad, not as a miss).
  const std::vector<uint64_t> want_miss = {19, 39, 79, 99};
  EXPECT_EQ(expected_miss_frames(plan, 100), want_miss);
}

TEST(SoakVerdict, CleanRunPasses) {
  const SoakPlan plan = demo_plan();
  const SoakVerdict v = judge_soak(plan, clean_facts(plan));
  EXPECT_TRUE(v.pass);
  EXPECT_TRUE(v.reasons.empty()) << v.reasons.front();
  EXPECT_EQ(v.expected_misses, 4u);
  EXPECT_EQ(v.expected_bad, 15u);
  EXPECT_EQ(v.unexplained_misses, 0u);
  EXPECT_EQ(v.faults_survived, 2u);
}

bool has_reason(const SoakVerdict& v, const std::string& part) {
  for (const std::string& r : v.reasons) {
    if (r.find(part) != std::string::npos) return true;
  }
  return false;
}

TEST(SoakVerdict, EachLossFailsWithItsReason) {
  const SoakPlan plan = demo_plan();
  {
    SoakFacts f = clean_facts(plan);
    f.miss_frames.push_back(50);  // a miss no injection explains
    f.misses += 1;
    f.completed -= 1;
    const SoakVerdict v = judge_soak(plan, f);
    EXPECT_FALSE(v.pass);
    EXPECT_EQ(v.unexplained_misses, 1u);
    EXPECT_TRUE(has_reason(v, "unexplained misses at frames 50")) << v.reasons.front();
  }
  {
    SoakFacts f = clean_facts(plan);
    f.miss_frames = {19, 39, 99};  // the injected overrun at 79 did not miss
    f.misses = 3;
    f.completed += 1;
    EXPECT_TRUE(has_reason(judge_soak(plan, f), "did not miss at frames 79"));
  }
  {
    SoakFacts f = clean_facts(plan);
    f.drop_frames = {3};
    f.drops = 1;
    f.completed -= 1;
    EXPECT_TRUE(has_reason(judge_soak(plan, f), "dropped frames 3"));
  }
  {
    SoakFacts f = clean_facts(plan);
    f.bad_frames.pop_back();  // frame 98 corrupted but not counted as bad
    f.bad -= 1;
    f.completed += 1;
    EXPECT_TRUE(has_reason(judge_soak(plan, f), "not counted as bad: 98"));
  }
  {
    SoakFacts f = clean_facts(plan);
    f.heap_allocs_after_start = 3;
    EXPECT_TRUE(has_reason(judge_soak(plan, f), "heap allocations after start: 3"));
    f.heap_allocs_after_start = 0;
    f.alloc_counting = false;
    EXPECT_TRUE(has_reason(judge_soak(plan, f), "not counted"));
  }
  {
    SoakFacts f = clean_facts(plan);
    f.rss_kb_end = f.rss_kb_start + 1024;  // 1 MB: not below the limit
    EXPECT_TRUE(has_reason(judge_soak(plan, f), "RSS grew by 1024 kB"));
    f.rss_known = false;
    EXPECT_TRUE(has_reason(judge_soak(plan, f), "RSS at start and end unknown"));
  }
  {
    SoakFacts f = clean_facts(plan);
    f.child_exit_code = 134;
    EXPECT_TRUE(has_reason(judge_soak(plan, f), "exited with status 134"));
  }
  {
    SoakFacts f = clean_facts(plan);
    f.faults.push_back({"RouDi restarted", 9.0, false, "did not get ready"});
    const SoakVerdict v = judge_soak(plan, f);
    EXPECT_TRUE(has_reason(v, "fault not survived: RouDi restarted (did not get ready)"));
    EXPECT_EQ(v.faults_survived, 2u);
  }
  {
    SoakFacts f = clean_facts(plan);
    f.frames = 50;  // stopped early
    f.completed = 50 - f.bad - f.misses;
    EXPECT_TRUE(has_reason(judge_soak(plan, f), "only 50 frames released"));
  }
  {
    SoakFacts f = clean_facts(plan);
    f.completed += 1;  // frames != completed + misses + drops + bad
    EXPECT_TRUE(has_reason(judge_soak(plan, f), "!= completed + misses + drops + bad"));
  }
}

TEST(SoakVerdict, WithoutTraceCountsAreCompared) {
  const SoakPlan plan = demo_plan();
  SoakFacts f = clean_facts(plan);
  f.trace_read = false;
  f.miss_frames.clear();
  f.bad_frames.clear();
  EXPECT_TRUE(judge_soak(plan, f).pass);
  f.misses += 1;
  f.completed -= 1;
  const SoakVerdict v = judge_soak(plan, f);
  EXPECT_FALSE(v.pass);
  EXPECT_TRUE(has_reason(v, "misses 5, the injection explains 4"));
}

// ---- parsers ----------------------------------------------------------------------------
TEST(RunRecords, TraceParsesAndRejectsBadLines) {
  // The header names every frame stage of the stage table, in pipeline order.
  const std::string header = trace_header() + "\n";
  EXPECT_EQ(header, "frame,release_ns,jitter_ns,map_ns,threshold_ns,esdt_ns,endpoint_ns,astar_ns,latency_ns,outcome\n");
  Expected<std::vector<TraceRow>> ok =
      parse_trace(header + "0,100,5,9,1,2,3,4,10,completed\n1,200,6,9,1,2,3,4,150,miss\n2,300,7,0,0,0,0,0,0,bad\n", "t");
  ASSERT_TRUE(ok.has_value()) << ok.error().message;
  ASSERT_EQ(ok->size(), 3u);
  EXPECT_EQ((*ok)[1].outcome, FrameOutcome::kMiss);
  EXPECT_EQ((*ok)[1].latency_ns, 150);
  EXPECT_EQ((*ok)[0].stage_ns[stage_position(StageId::kMap)], 9);
  EXPECT_EQ((*ok)[0].stage_ns[stage_position(StageId::kAstar)], 4);
  Expected<std::vector<TraceRow>> bad_outcome = parse_trace(header + "0,1,1,1,1,1,1,1,1,late\n", "t.csv");
  ASSERT_FALSE(bad_outcome.has_value());
  EXPECT_NE(bad_outcome.error().message.find("t.csv:2"), std::string::npos) << bad_outcome.error().message;
  EXPECT_FALSE(parse_trace(header + "0,1,x,1,1,1,1,1,1,bad\n", "t").has_value());
  // A trace of the first version (no map column) is refused with the header it expected.
  EXPECT_FALSE(parse_trace("frame,release_ns,jitter_ns,threshold_ns,esdt_ns,endpoint_ns,astar_ns,latency_ns,outcome\n", "t").has_value());
  EXPECT_FALSE(parse_trace(header + "0,1,1\n", "t").has_value());
  EXPECT_FALSE(parse_trace("frame,other\n", "t").has_value());
}

TEST(RunRecords, PercentilesNearestRank) {
  std::vector<double> v;
  for (int i = 1; i <= 1000; ++i) v.push_back(i);
  const SamplePercentiles p = percentiles_of(v);
  EXPECT_EQ(p.p50, 500.0);
  EXPECT_EQ(p.p99, 990.0);
  EXPECT_EQ(p.p999, 999.0);
  EXPECT_EQ(p.max, 1000.0);
  EXPECT_EQ(p.count, 1000u);
  EXPECT_EQ(percentiles_of({}).count, 0u);
}

TEST(RunRecords, CyclictestHistogram) {
  // The shape of `cyclictest -t1 -q -h 10` output: 100 samples, 90 at 3 us, 9 at 7 us,
  // 1 overflow (max 25 us).
  std::string text = "# /dev/cpu_dma_latency set to 0us\n# Histogram\n";
  for (int us = 0; us < 10; ++us) {
    char line[32];
    std::snprintf(line, sizeof line, "%06d %06d\n", us, us == 3 ? 90 : us == 7 ? 9 : 0);
    text += line;
  }
  text += "# Total: 000000099\n# Min Latencies: 00003\n# Avg Latencies: 00004\n"
          "# Max Latencies: 00025\n# Histogram Overflows: 00001\n# Histogram Overflow at cycle number:\n# Thread 0: 00042\n";
  Expected<CyclictestResult> r = parse_cyclictest(text);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->overflows, 1u);
  EXPECT_EQ(r->max_us, 25.0);
  const SamplePercentiles p = r->percentiles();
  EXPECT_EQ(p.count, 100u);
  EXPECT_EQ(p.p50, 3.0);
  EXPECT_EQ(p.p99, 7.0);
  EXPECT_EQ(p.p999, 25.0);  // in the overflow
  EXPECT_FALSE(parse_cyclictest("T: 0 ( 1) P:80 I:1000 C: 10 Min: 1 Act: 2 Avg: 2 Max: 5\n").has_value());
}

TEST(JsonReader, ParsesAditSummaryShapes) {
  Expected<JsonValue> v = parse_json(
      "{\"frames\": 20, \"realtime\": true, \"latency_ms\": {\"frame\": {\"p99\": 3.5}}, "
      "\"threads\": [{\"name\": \"adit-release\"}], \"s\": \"a\\\"b\", \"n\": null}\n");
  ASSERT_TRUE(v.has_value()) << v.error().message;
  EXPECT_EQ(v->number_at("frames"), 20.0);
  EXPECT_EQ(v->number_at("latency_ms.frame.p99"), 3.5);
  EXPECT_EQ(v->number_at("latency_ms.frame.p50", -1.0), -1.0);
  EXPECT_TRUE(v->find("realtime")->boolean);
  EXPECT_EQ(v->find("threads")->items.size(), 1u);
  EXPECT_EQ(v->find("s")->text, "a\"b");
  Expected<JsonValue> again = parse_json(to_json_text(*v));
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->number_at("latency_ms.frame.p99"), 3.5);
  EXPECT_FALSE(parse_json("{\"a\": 1,}").has_value());
  EXPECT_FALSE(parse_json("{\"a\": 1} x").has_value());
  EXPECT_FALSE(parse_json("[1, 2").has_value());
}

// ---- the commands -----------------------------------------------------------------------
std::string adit() {
  const std::string bin = test::adit_binary();
  return bin.empty() ? "" : "'" + bin + "'";
}

// True when `adit run` runs the pipeline here; else the reason (for GTEST_SKIP).
bool pipeline_runs(std::string& why) {
  const std::string dir = test::make_temp_dir();
  const test::CommandResult r =
      test::run_command(adit() + " run --frames 5 --no-dds --quiet --summary " + dir + "/s.json 2>&1");
  std::remove((dir + "/s.json").c_str());
  rmdir(dir.c_str());
  if (r.exit_code != 0) why = "adit run is not the pipeline yet (exit " + std::to_string(r.exit_code) + "): " + r.output;
  return r.exit_code == 0;
}

void remove_tree(const std::string& dir) { test::run_command("rm -rf '" + dir + "'"); }

TEST(AditProfile, BadOptionsExit2) {
  if (adit().empty()) GTEST_SKIP() << "ADIT_BIN unknown";
  for (const char* args : {" profile --duration 0", " profile --frames 2.5", " profile --bogus",
                           " profile --duration 3 --frames 30", " profile --hist-max-us 5"}) {
    EXPECT_EQ(test::run_command(adit() + args + " 2>/dev/null").exit_code, 2) << args;
  }
  // One line naming the command, the option and the value (ArgReader's wording).
  for (const auto& [args, line] : std::vector<std::pair<std::string, std::string>>{
           {" profile --resolution 0", "adit profile: --resolution 0 is out of range (0, 10]\n"},
           {" profile --frames 2.5", "adit profile: --frames '2.5' is not a non-negative integer\n"},
           {" profile --bogus", "adit profile: unknown option '--bogus' (try --help)\n"}}) {
    const test::CommandResult bad = test::run_command(adit() + args + " 2>&1");
    EXPECT_EQ(bad.exit_code, 2) << args;
    EXPECT_EQ(bad.output, line) << args;
  }
  EXPECT_EQ(test::run_command(adit() + " profile --help >/dev/null").exit_code, 0);
  // A world adit run would refuse: exit 2 before anything runs, naming the built-in worlds,
  // and no report directory made.
  const std::string dir = test::make_temp_dir() + "/report";
  const test::CommandResult r =
      test::run_command(adit() + " profile --frames 10 --world nowhere --out " + dir + " 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--world 'nowhere': not a built-in world (small, subt"), std::string::npos) << r.output;
  EXPECT_NE(test::run_command("test -e '" + dir + "'").exit_code, 0) << "a report directory was made";
  remove_tree(dir.substr(0, dir.size() - 7));
}

TEST(AditProfile, ThreeSecondsGiveJsonAndPngs) {
  if (adit().empty()) GTEST_SKIP() << "ADIT_BIN unknown";
  std::string why;
  if (!pipeline_runs(why)) GTEST_SKIP() << why;
  const std::string dir = test::make_temp_dir() + "/report";
  const bool ct = program_on_path("cyclictest");
  const test::CommandResult r =
      test::run_command(adit() + " profile --duration 3 --out " + dir + (ct ? " --cyclictest" : "") + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("report: " + dir), std::string::npos) << r.output;
  Expected<JsonValue> j = read_json_file(dir + "/profile.json");
  ASSERT_TRUE(j.has_value()) << j.error().message;
  for (const char* key : {"frames", "completed", "misses", "drops", "bad", "heap_allocs_after_start",
                          "latency_ms.threshold.p99", "latency_ms.esdt.p50", "latency_ms.endpoint.p999",
                          "latency_ms.astar.max", "latency_ms.frame.p99", "jitter_us.p999", "threads", "process"}) {
    EXPECT_NE(j->find(key), nullptr) << key;
  }
  EXPECT_GE(j->number_at("frames"), 25.0);
  EXPECT_EQ(j->number_at("latency_ms.frame.count"), j->number_at("completed") + j->number_at("misses"));
  std::vector<std::string> pngs = {"latency_histograms.png", "latency_over_time.png"};
  if (ct) {
    pngs.push_back("jitter_vs_cyclictest.png");
    EXPECT_GT(j->number_at("cyclictest.latency_us.count"), 1000.0);
    EXPECT_EQ(j->number_at("cyclictest.interval_us"), 1000.0);
    EXPECT_NE(j->find("jitter_ratio.p999"), nullptr);
  }
  for (const std::string& png : pngs) {
    Expected<GrayImage> img = read_png(dir + "/" + png);
    ASSERT_TRUE(img.has_value()) << png << ": " << img.error().message;
    EXPECT_GE(img->width, 800) << png;
  }
  remove_tree(dir.substr(0, dir.size() - std::string("/report").size()));
}

TEST(AditSoak, BadOptionsExit2) {
  if (adit().empty()) GTEST_SKIP() << "ADIT_BIN unknown";
  for (const char* args : {" soak", " soak --duration 5", " soak --duration x", " soak --duration 20 --bogus"}) {
    EXPECT_EQ(test::run_command(adit() + args + " 2>/dev/null").exit_code, 2) << args;
  }
  for (const auto& [args, line] : std::vector<std::pair<std::string, std::string>>{
           {" soak --duration 5", "adit soak: --duration 5 is out of range [10, 1000000]\n"},
           {" soak --duration 20 --resolution x", "adit soak: --resolution 'x' is not a number\n"},
           {" soak --duration 20 --bogus", "adit soak: unknown option '--bogus' (try --help)\n"}}) {
    const test::CommandResult bad = test::run_command(adit() + args + " 2>&1");
    EXPECT_EQ(bad.exit_code, 2) << args;
    EXPECT_EQ(bad.output, line) << args;
  }
  // A world adit run would refuse: exit 2 before anything runs, naming the built-in worlds.
  const std::string dir = test::make_temp_dir();
  const test::CommandResult r =
      test::run_command(adit() + " soak --duration 10 --no-roudi --world nowhere --out " + dir + " 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--world 'nowhere': not a built-in world (small, subt"), std::string::npos) << r.output;
  remove_tree(dir);
  EXPECT_EQ(test::run_command(adit() + " soak --help >/dev/null").exit_code, 0);
}

// --break-deadline: A*'s overrun misses the deadline on purpose; the soak must find exactly
// those misses.
TEST(AditSoak, FifteenSecondsWithFaultsPass) {
  if (adit().empty()) GTEST_SKIP() << "ADIT_BIN unknown";
  std::string why;
  if (!pipeline_runs(why)) GTEST_SKIP() << why;
  const std::string dir = test::make_temp_dir();
  const test::CommandResult r =
      test::run_command(adit() + " soak --duration 15 --break-deadline --out " + dir + " 2>&1");
  EXPECT_NE(r.output.find("soak: "), std::string::npos) << "no progress line: " << r.output;
  Expected<JsonValue> j = read_json_file(dir + "/soak.json");
  ASSERT_TRUE(j.has_value()) << j.error().message << "\n" << r.output;
  // Timing is not asserted: on a loaded machine (other tests on the same core) a frame may
  // miss or drop for reasons the injection does not explain. Everything else must hold.
  std::vector<std::string> timing;
  for (const JsonValue& reason : j->find("reasons")->items) {
    const std::string& text = reason.text;
    if (text.rfind("unexplained misses at frames", 0) == 0 || text.rfind("dropped frames", 0) == 0) {
      timing.push_back(text);
    } else {
      ADD_FAILURE() << text << "\n" << r.output;
    }
  }
  if (timing.empty()) {
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(j->find("pass")->boolean);
    EXPECT_NE(r.output.find("verdict: PASS"), std::string::npos) << r.output;
    EXPECT_EQ(j->number_at("misses"), j->number_at("expected_misses"));
  } else {
    EXPECT_EQ(r.exit_code, 1);
    std::printf("note: timing losses on this (loaded?) machine, not asserted: %s\n", timing.front().c_str());
  }
  EXPECT_GE(j->number_at("frames"), 148.0);
  EXPECT_GT(j->number_at("expected_misses"), 0.0);  // the deadline-breaking overrun did hit
  EXPECT_GE(j->number_at("misses"), j->number_at("expected_misses"));
  EXPECT_EQ(j->number_at("bad"), j->number_at("expected_bad"));
  for (const JsonValue& fault : j->find("faults")->items) {
    EXPECT_TRUE(fault.find("survived")->boolean) << fault.find("what")->text << ": " << fault.find("detail")->text;
  }
  EXPECT_GE(j->find("faults")->items.size(), 5u);
  remove_tree(dir);
}

// A soak outlives builds: with its program file removed after the start, it still starts its
// subscribers (from /proc/self/exe, not from the path, which now ends in " (deleted)").
TEST(AditSoak, StartsItsChildrenAfterItsProgramFileIsRemoved) {
  if (adit().empty()) GTEST_SKIP() << "ADIT_BIN unknown";
  std::string why;
  if (!pipeline_runs(why)) GTEST_SKIP() << why;
  const std::string dir = test::make_temp_dir();
  // The subscriber joins at 10 % of the soak (1.2 s): the copy is gone by then.
  const test::CommandResult r = test::run_command(
      "cp " + adit() + " " + dir + "/adit && { " + dir + "/adit soak --duration 12 --no-roudi --out " + dir +
      "/report > " + dir + "/soak.out 2>&1 & sleep 0.4; rm " + dir + "/adit; wait; }; cat " + dir + "/soak.out");
  Expected<JsonValue> j = read_json_file(dir + "/report/soak.json");
  ASSERT_TRUE(j.has_value()) << j.error().message << "\n" << r.output;
  int subscribers = 0;
  for (const JsonValue& fault : j->find("faults")->items) {
    const std::string& what = fault.find("what")->text;
    if (what.find("subscriber") == std::string::npos) continue;
    ++subscribers;
    EXPECT_TRUE(fault.find("survived")->boolean) << what << ": " << fault.find("detail")->text << "\n" << r.output;
  }
  if (r.output.find("built without DDS") == std::string::npos) {
    EXPECT_GE(subscribers, 2) << r.output;
  }
  remove_tree(dir);
}

// The default plan: every overrun fits the deadline, so no miss is expected (any miss fails
// the verdict); both stages' overruns are counted.
TEST(AditSoak, DefaultOverrunsFitTheDeadline) {
  if (adit().empty()) GTEST_SKIP() << "ADIT_BIN unknown";
  std::string why;
  if (!pipeline_runs(why)) GTEST_SKIP() << why;
  const std::string dir = test::make_temp_dir();
  const test::CommandResult r =
      test::run_command(adit() + " soak --duration 10 --no-roudi --out " + dir + " 2>&1");
  Expected<JsonValue> j = read_json_file(dir + "/soak.json");
  ASSERT_TRUE(j.has_value()) << j.error().message << "\n" << r.output;
  EXPECT_EQ(j->number_at("expected_misses"), 0.0);
  int within = 0;
  for (const JsonValue& fault : j->find("faults")->items) {
    const std::string& what = fault.find("what")->text;
    EXPECT_EQ(what.find("breaking the deadline"), std::string::npos) << what;
    if (what.find("within the deadline") != std::string::npos) {
      ++within;
      EXPECT_TRUE(fault.find("survived")->boolean) << what << ": " << fault.find("detail")->text;
    }
  }
  EXPECT_EQ(within, 2) << r.output;
  remove_tree(dir);
}

}  // namespace
}  // namespace adit::cli
