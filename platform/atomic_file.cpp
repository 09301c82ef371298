#include "platform/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <utility>

namespace adit {
namespace {

std::string folder_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string name_of(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The open temporaries, for the signal handler: fixed slots of plain chars (a handler may
// not allocate or lock). A slot is claimed with a CAS on `used`, and its path is written
// before `ready` is set; the handler unlinks only ready slots.
constexpr int kSlots = 16;
struct TempSlot {
  std::atomic<bool> used{false};
  std::atomic<bool> ready{false};
  char path[4096];
};
TempSlot g_slots[kSlots];

int register_temp(const std::string& path) {
  if (path.size() >= sizeof(TempSlot::path)) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (g_slots[i].used.compare_exchange_strong(expected, true)) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      g_slots[i].ready.store(true);
      return i;
    }
  }
  return -1;  // more than kSlots at once: that one is not cleaned up on a signal
}

void unregister_temp(int slot) {
  if (slot < 0) return;
  g_slots[slot].ready.store(false);
  g_slots[slot].used.store(false);
}

extern "C" void remove_temporaries_and_die(int signo) {
  for (TempSlot& s : g_slots) {
    if (s.ready.load()) ::unlink(s.path);
  }
  ::signal(signo, SIG_DFL);
  ::raise(signo);
}

mode_t file_mode() {
  const mode_t mask = umask(0);
  umask(mask);
  return static_cast<mode_t>(0666 & ~mask);
}

}  // namespace

Expected<AtomicFile> AtomicFile::create(const std::string& path) {
  if (path.empty()) return make_error("output file: empty path");
  AtomicFile f;
  f.path_ = path;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    return make_error(path + ": cannot write: is a directory");
  }
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    f.file_ = std::fopen(path.c_str(), "wb");
    if (f.file_ == nullptr) return make_error(path + ": cannot write: " + std::strerror(errno));
    return f;
  }
  std::string templ = folder_of(path) + "/." + name_of(path) + ".tmp-XXXXXX";
  const int fd = ::mkstemp(templ.data());
  if (fd < 0) return make_error(path + ": cannot write: " + std::strerror(errno));
  (void)::fchmod(fd, file_mode());
  f.temp_ = templ;
  f.slot_ = register_temp(templ);
  f.file_ = ::fdopen(fd, "wb");
  if (f.file_ == nullptr) {
    const int err = errno;
    ::close(fd);
    ::unlink(templ.c_str());
    return make_error(path + ": cannot write: " + std::strerror(err));
  }
  return f;
}

AtomicFile::AtomicFile(AtomicFile&& other) noexcept
    : path_(std::move(other.path_)),
      temp_(std::move(other.temp_)),
      file_(std::exchange(other.file_, nullptr)),
      error_(std::move(other.error_)),
      slot_(std::exchange(other.slot_, -1)) {
  other.temp_.clear();
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() noexcept {
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
  if (!temp_.empty()) ::unlink(temp_.c_str());
  temp_.clear();
  unregister_temp(std::exchange(slot_, -1));
}

Status AtomicFile::fail(const char* what, int err) {
  if (error_.empty()) error_ = path_ + ": " + what + ": " + std::strerror(err);
  discard();
  return make_error(error_);
}

Status AtomicFile::write(std::string_view bytes) {
  if (!error_.empty()) return make_error(error_);
  if (file_ == nullptr) return make_error(path_ + ": write after commit");
  if (bytes.empty()) return {};
  errno = 0;
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) {
    return fail("write failed", errno != 0 ? errno : EIO);
  }
  return {};
}

Status AtomicFile::commit() {
  if (!error_.empty()) return make_error(error_);
  if (file_ == nullptr) return make_error(path_ + ": committed twice");
  errno = 0;
  if (std::fflush(file_) != 0 || std::ferror(file_) != 0) return fail("write failed", errno != 0 ? errno : EIO);
  if (!temp_.empty() && ::fsync(::fileno(file_)) != 0) return fail("write failed (fsync)", errno);
  std::FILE* f = std::exchange(file_, nullptr);
  if (std::fclose(f) != 0) return fail("write failed (close)", errno);
  if (!temp_.empty()) {
    if (::rename(temp_.c_str(), path_.c_str()) != 0) return fail("cannot rename the finished file over it", errno);
    temp_.clear();
    unregister_temp(std::exchange(slot_, -1));
  }
  return {};
}

Status write_file_atomic(const std::string& path, std::string_view bytes) {
  Expected<AtomicFile> f = AtomicFile::create(path);
  if (!f) return f.error();
  if (Status w = f->write(bytes); !w) return w;
  return f->commit();
}

Status check_output_path(const std::string& path, const std::string& option) {
  const std::string who = option.empty() ? path : option + " " + path;
  if (path.empty()) return make_error(option + ": empty path");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return make_error(who + ": cannot write: is a directory");
    if (!S_ISREG(st.st_mode)) {
      if (::access(path.c_str(), W_OK) != 0) return make_error(who + ": cannot write: " + std::strerror(errno));
      return {};
    }
  }
  std::string templ = folder_of(path) + "/." + name_of(path) + ".check-XXXXXX";
  const int fd = ::mkstemp(templ.data());
  if (fd < 0) return make_error(who + ": cannot write: " + std::strerror(errno));
  ::close(fd);
  ::unlink(templ.c_str());
  return {};
}

void remove_temporaries_on_signal() {
  struct sigaction action {};
  action.sa_handler = remove_temporaries_and_die;
  sigemptyset(&action.sa_mask);
  for (int signo : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(signo, &action, nullptr);
}

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) != 0 || ::stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

}  // namespace adit
