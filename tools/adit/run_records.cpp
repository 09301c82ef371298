#include "tools/adit/run_records.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "platform/file_bytes.h"
#include "platform/printable.h"
#include "tools/adit/child_process.h"

namespace adit::cli {
namespace {

bool parse_i64(const std::string& s, int64_t& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (*end != '\0') return false;
  out = v;
  return true;
}

// Value after "# Key:" on one of cyclictest's summary lines.
bool summary_value(const std::string& line, const char* key, double& out) {
  const std::string k = std::string("# ") + key + ":";
  if (line.compare(0, k.size(), k) != 0) return false;
  out = std::strtod(line.c_str() + k.size(), nullptr);
  return true;
}

}  // namespace

std::string trace_header() {
  std::string h = "frame,release_ns,jitter_ns";
  for (const StageInfo& s : kFrameStages) h += std::string(",") + s.name + "_ns";
  return h + ",latency_ns,outcome";
}

Expected<std::vector<TraceRow>> parse_trace(const std::string& text, const std::string& name) {
  const std::string header = trace_header();
  constexpr std::size_t kIntegers = 3 + kFrameStageCount + 1;  // then the outcome
  std::vector<TraceRow> rows;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_no == 1) {
      if (line != header) {
        return make_error(name + ":1: expected the header '" + header + "', got '" + printable(line) + "'");
      }
      continue;
    }
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = line.find(',', start);
      f.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    const std::string where = name + ":" + std::to_string(line_no) + ": ";
    if (f.size() != kIntegers + 1) {
      return make_error(where + "expected " + std::to_string(kIntegers + 1) + " fields, got " + std::to_string(f.size()));
    }
    TraceRow r;
    int64_t v[kIntegers] = {};
    for (std::size_t i = 0; i < kIntegers; ++i) {
      if (!parse_i64(f[i], v[i])) {
        return make_error(where + "field " + std::to_string(i + 1) + " '" + f[i] + "' is not an integer");
      }
    }
    if (v[0] < 0) return make_error(where + "negative frame number");
    r.frame = static_cast<uint64_t>(v[0]);
    r.release_ns = v[1];
    r.jitter_ns = v[2];
    for (std::size_t i = 0; i < kFrameStageCount; ++i) r.stage_ns[i] = v[3 + i];
    r.latency_ns = v[kIntegers - 1];
    const std::string& o = f[kIntegers];
    if (o == "completed") r.outcome = FrameOutcome::kCompleted;
    else if (o == "miss") r.outcome = FrameOutcome::kMiss;
    else if (o == "drop") r.outcome = FrameOutcome::kDrop;
    else if (o == "bad") r.outcome = FrameOutcome::kBad;
    else return make_error(where + "outcome '" + o + "' is not completed|miss|drop|bad");
    rows.push_back(r);
  }
  if (line_no == 0) return make_error(name + ": empty trace (no header)");
  return rows;
}

Expected<std::vector<TraceRow>> read_trace(const std::string& path) {
  Expected<std::string> text = read_file_bytes(path);  // size-checked, errors with errno's reason
  if (!text) return text.error();
  return parse_trace(*text, path);
}

SamplePercentiles percentiles_of(std::vector<double> v) {
  SamplePercentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  const auto rank = [&](double q) {
    // Nearest rank: the smallest value with at least q of the samples at or below it.
    const double r = std::ceil(q * static_cast<double>(v.size()));
    const std::size_t i = r < 1.0 ? 0 : static_cast<std::size_t>(r) - 1;
    return v[std::min(i, v.size() - 1)];
  };
  p.p50 = rank(0.50);
  p.p99 = rank(0.99);
  p.p999 = rank(0.999);
  p.max = v.back();
  p.count = v.size();
  return p;
}

SamplePercentiles CyclictestResult::percentiles() const {
  SamplePercentiles p;
  uint64_t in_hist = 0;
  for (uint64_t c : histogram_us) in_hist += c;
  const uint64_t n = in_hist + overflows;
  if (n == 0) return p;
  p.count = n;
  p.max = max_us;
  const auto at = [&](double q) {
    const double r = std::ceil(q * static_cast<double>(n));
    const uint64_t need = r < 1.0 ? 1 : static_cast<uint64_t>(r);
    uint64_t seen = 0;
    for (std::size_t us = 0; us < histogram_us.size(); ++us) {
      seen += histogram_us[us];
      if (seen >= need) return static_cast<double>(us);
    }
    return max_us;  // in the overflow
  };
  p.p50 = at(0.50);
  p.p99 = at(0.99);
  p.p999 = at(0.999);
  return p;
}

Expected<CyclictestResult> parse_cyclictest(const std::string& text) {
  CyclictestResult r;
  std::istringstream in(text);
  std::string line;
  bool in_hist = false, saw_hist = false, saw_max = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line == "# Histogram") {
      in_hist = saw_hist = true;
      continue;
    }
    double v = 0.0;
    if (summary_value(line, "Total", v)) r.total = static_cast<uint64_t>(v);
    else if (summary_value(line, "Min Latencies", v)) r.min_us = v;
    else if (summary_value(line, "Avg Latencies", v)) r.avg_us = v;
    else if (summary_value(line, "Max Latencies", v)) {
      r.max_us = v;
      saw_max = true;
    } else if (summary_value(line, "Histogram Overflows", v)) r.overflows = static_cast<uint64_t>(v);
    if (!line.empty() && line[0] == '#') {
      in_hist = false;
      continue;
    }
    if (!in_hist || line.empty()) continue;
    unsigned long long bucket = 0, count = 0;
    if (std::sscanf(line.c_str(), "%llu %llu", &bucket, &count) != 2 || bucket > 10000000ULL) {
      return make_error("cyclictest: unexpected histogram line '" + line + "'");
    }
    if (r.histogram_us.size() <= bucket) r.histogram_us.resize(static_cast<std::size_t>(bucket) + 1, 0);
    r.histogram_us[static_cast<std::size_t>(bucket)] += count;
  }
  if (!saw_hist) return make_error("cyclictest: no '# Histogram' section in its output (was -h given?)");
  if (!saw_max) return make_error("cyclictest: no '# Max Latencies' line in its output");
  return r;
}

}  // namespace adit::cli
