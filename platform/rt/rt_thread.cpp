#include "platform/rt/rt_thread.h"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <utility>

#include "platform/rt/memory_lock.h"

namespace adit::rt {
namespace {

std::atomic<bool> g_denied{false};
std::atomic<int> g_warnings{0};
std::atomic<bool> g_warned{false};

bool env_denies_realtime() noexcept {
  const char* v = std::getenv("ADIT_NO_REALTIME");
  return v != nullptr && v[0] != '\0' && std::strcmp(v, "0") != 0;
}

void warn_no_realtime_once(const char* why) noexcept {
  if (g_warned.exchange(true)) return;
  g_warnings.fetch_add(1);
  if (env_denies_realtime()) {
    // Asked for, not refused: say so (the old text blamed permissions).
    std::fprintf(stderr, "adit: real-time scheduling off (ADIT_NO_REALTIME is set); running with SCHED_OTHER\n");
    return;
  }
  std::fprintf(stderr,
               "adit: warning: real-time scheduling not permitted (%s); running with "
               "SCHED_OTHER\n",
               why);
}

}  // namespace

const char* to_string(SchedPolicy policy) noexcept {
  return policy == SchedPolicy::kFifo ? "FIFO" : "OTHER";
}

void set_realtime_denied(bool denied) noexcept { g_denied.store(denied); }
bool realtime_denied() noexcept { return g_denied.load() || env_denies_realtime(); }
int realtime_warning_count() noexcept { return g_warnings.load(); }

Status validate(const ThreadConfig& config) {
  if (config.name.empty() || config.name.size() > 15) {
    return make_error("thread name \"" + config.name + "\": must be 1..15 characters");
  }
  if (config.cpu < -1) {
    return make_error("thread " + config.name + ": cpu = " + std::to_string(config.cpu) +
                      ": must be >= 0, or -1 for no affinity");
  }
  if (config.policy == SchedPolicy::kFifo && (config.priority < 1 || config.priority > 99)) {
    return make_error("thread " + config.name + ": priority = " +
                      std::to_string(config.priority) + ": SCHED_FIFO needs 1..99");
  }
  return {};
}

AppliedThread apply_to_current_thread(const ThreadConfig& config) noexcept {
  AppliedThread applied;
  applied.name = config.name;
  const pthread_t self = pthread_self();
  pthread_setname_np(self, config.name.substr(0, 15).c_str());

  if (config.cpu >= 0) {
    const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    int err = EINVAL;
    if (config.cpu < cpus && config.cpu < CPU_SETSIZE) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(static_cast<std::size_t>(config.cpu), &set);
      err = pthread_setaffinity_np(self, sizeof(set), &set);
    }
    if (err == 0) {
      applied.cpu = config.cpu;
    } else {
      std::fprintf(stderr, "adit: warning: thread %s: cannot pin to cpu %d (%s, %ld online)\n",
                   config.name.c_str(), config.cpu, std::strerror(err), cpus);
    }
  }

  if (config.policy == SchedPolicy::kFifo) {
    int err = EPERM;  // also when denied on purpose (set_realtime_denied, ADIT_NO_REALTIME)
    if (!realtime_denied()) {
      sched_param param{};
      param.sched_priority = config.priority;
      err = pthread_setschedparam(self, SCHED_FIFO, &param);
    }
    if (err == 0) {
      applied.policy = SchedPolicy::kFifo;
      applied.priority = config.priority;
      applied.realtime = true;
    } else {
      warn_no_realtime_once(std::strerror(err));
    }
  }
  return applied;
}

Status RtThread::start(const ThreadConfig& config, std::function<void()> body) {
  if (Status ok = validate(config); !ok) return ok;
  if (thread_.joinable()) return make_error("thread " + config.name + ": already started");
  std::mutex mutex;
  std::condition_variable cv;
  bool ready = false;
  AppliedThread applied;
  thread_ = std::thread([&, body = std::move(body)]() mutable {
    AppliedThread result = apply_to_current_thread(config);
    prefault_stack();
    {
      std::lock_guard<std::mutex> lock(mutex);
      applied = std::move(result);
      ready = true;
      cv.notify_one();  // under the lock: start() cannot return and destroy cv before this
    }
    // From here the locals of start() may be gone; only `body` (moved in) is used.
    body();
  });
  std::unique_lock<std::mutex> lock(mutex);
  cv.wait(lock, [&] { return ready; });
  applied_ = std::move(applied);
  return {};
}

void RtThread::join() {
  if (thread_.joinable()) thread_.join();
}

RtThread::~RtThread() { join(); }

}  // namespace adit::rt
