#include "tools/adit/trace_sink.h"

#include "tools/adit/run_records.h"

#include <cerrno>
#include <cmath>
#include <cstring>

namespace adit::cli {

Expected<std::unique_ptr<TraceSink>> TraceSink::create(const std::string& path, double deadline_ms) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (file == nullptr) {
    return make_error("--trace '" + path + "': " + std::strerror(errno));
  }
  std::fprintf(file, "%s\n", trace_header().c_str());
  return std::unique_ptr<TraceSink>(new TraceSink(file, std::llround(deadline_ms * 1e6)));
}

TraceSink::~TraceSink() {
  if (file_ != nullptr) std::fclose(file_);
}

void TraceSink::on_event(const TelemetryEvent& e) {
  const char* outcome = nullptr;
  switch (e.kind) {
    case TelemetryKind::kFrameDone: outcome = e.latency_ns > deadline_ns_ ? "miss" : "completed"; break;
    case TelemetryKind::kFrameDropped: outcome = "drop"; break;
    case TelemetryKind::kFrameBad: outcome = "bad"; break;
    default: return;  // misses are also reported as kFrameDone; overruns are not frames
  }
  std::fprintf(file_, "%llu,%lld,%lld", static_cast<unsigned long long>(e.frame),
               static_cast<long long>(e.release_ns), static_cast<long long>(e.jitter_ns));
  for (int64_t ns : e.stage_ns) std::fprintf(file_, ",%lld", static_cast<long long>(ns));
  std::fprintf(file_, ",%lld,%s\n", static_cast<long long>(e.latency_ns), outcome);
  ++lines_;
}

void TraceSink::flush() { std::fflush(file_); }

}  // namespace adit::cli
