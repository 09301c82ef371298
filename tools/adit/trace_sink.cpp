#include "tools/adit/trace_sink.h"

#include <cmath>

#include "tools/adit/run_records.h"

namespace adit::cli {

Expected<std::unique_ptr<TraceSink>> TraceSink::create(const std::string& path, double deadline_ms) {
  Expected<AtomicFile> file = AtomicFile::create(path);
  if (!file) return make_error("--trace: " + file.error().message);
  std::fprintf(file->stream(), "%s\n", trace_header().c_str());
  return std::unique_ptr<TraceSink>(new TraceSink(std::move(*file), std::llround(deadline_ms * 1e6)));
}

void TraceSink::on_event(const TelemetryEvent& e) {
  const char* outcome = nullptr;
  switch (e.kind) {
    case TelemetryKind::kFrameDone: outcome = e.latency_ns > deadline_ns_ ? "miss" : "completed"; break;
    case TelemetryKind::kFrameDropped: outcome = "drop"; break;
    case TelemetryKind::kFrameBad: outcome = "bad"; break;
    default: return;  // misses are also reported as kFrameDone; overruns are not frames
  }
  std::FILE* out = file_.stream();
  if (out == nullptr) return;  // finished
  std::fprintf(out, "%llu,%lld,%lld", static_cast<unsigned long long>(e.frame),
               static_cast<long long>(e.release_ns), static_cast<long long>(e.jitter_ns));
  for (int64_t ns : e.stage_ns) std::fprintf(out, ",%lld", static_cast<long long>(ns));
  std::fprintf(out, ",%lld,%s\n", static_cast<long long>(e.latency_ns), outcome);
  ++lines_;
}

Status TraceSink::finish() { return file_.commit(); }

}  // namespace adit::cli
