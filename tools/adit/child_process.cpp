#include "tools/adit/child_process.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace adit::cli {
namespace {

void sleep_ms(int ms) {
  timespec ts{ms / 1000, static_cast<long>(ms % 1000) * 1000000L};
  nanosleep(&ts, nullptr);
}

int open_out(const std::string& path) {
  if (path.empty()) return open("/dev/null", O_WRONLY | O_CLOEXEC);
  return open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
}

}  // namespace

ChildProcess::ChildProcess(ChildProcess&& o) noexcept
    : pid_(o.pid_), name_(std::move(o.name_)), exited_(o.exited_), signaled_(o.signaled_),
      exit_code_(o.exit_code_) {
  o.pid_ = -1;
}

ChildProcess& ChildProcess::operator=(ChildProcess&& o) noexcept {
  if (this != &o) {
    if (pid_ > 0 && !exited_) stop(SIGKILL, 1.0);
    pid_ = o.pid_;
    name_ = std::move(o.name_);
    exited_ = o.exited_;
    signaled_ = o.signaled_;
    exit_code_ = o.exit_code_;
    o.pid_ = -1;
  }
  return *this;
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !exited_) stop(SIGKILL, 2.0);
}

Expected<ChildProcess> ChildProcess::start(const std::vector<std::string>& argv,
                                           const std::string& stdout_path,
                                           const std::string& stderr_path,
                                           const std::vector<std::string>& env) {
  if (argv.empty()) return make_error("child process: empty command");
  const int out = open_out(stdout_path);
  const int err = open_out(stderr_path);
  if (out < 0 || err < 0) {
    if (out >= 0) close(out);
    if (err >= 0) close(err);
    return make_error("child process " + argv[0] + ": cannot create '" +
                      (out < 0 ? stdout_path : stderr_path) + "': " + std::strerror(errno));
  }
  std::vector<std::string> env_copy = env;  // putenv keeps the pointers
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // The exec error travels back through a close-on-exec pipe.
  int report[2];
  if (pipe2(report, O_CLOEXEC) != 0) return make_error("child process: pipe failed");
  const pid_t pid = fork();
  if (pid < 0) {
    close(out);
    close(err);
    close(report[0]);
    close(report[1]);
    return make_error("child process " + argv[0] + ": fork failed: " + std::strerror(errno));
  }
  if (pid == 0) {
    setpgid(0, 0);
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    const int devnull = open("/dev/null", O_RDONLY);
    if (devnull >= 0) dup2(devnull, STDIN_FILENO);
    // Default dispositions and an empty mask for the new program.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGINT, SIG_DFL);
    ::signal(SIGTERM, SIG_DFL);
    ::signal(SIGPIPE, SIG_DFL);
    for (std::string& e : env_copy) putenv(e.data());
    execvp(args[0], args.data());
    const int e = errno;
    ssize_t ignored = write(report[1], &e, sizeof e);
    (void)ignored;
    _exit(127);
  }
  setpgid(pid, pid);  // also from the parent, so it holds before we might signal
  close(out);
  close(err);
  close(report[1]);
  int exec_errno = 0;
  const ssize_t n = read(report[0], &exec_errno, sizeof exec_errno);
  close(report[0]);
  ChildProcess c;
  c.pid_ = pid;
  c.name_ = argv[0];
  if (n == static_cast<ssize_t>(sizeof exec_errno)) {
    c.wait(5.0);
    return make_error("child process " + argv[0] + ": cannot run it: " + std::strerror(exec_errno));
  }
  return c;
}

void ChildProcess::record(int status) noexcept {
  exited_ = true;
  if (WIFEXITED(status)) {
    exit_code_ = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    signaled_ = true;
    exit_code_ = 128 + WTERMSIG(status);
  }
}

bool ChildProcess::running() {
  if (pid_ <= 0 || exited_) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    record(status);
    return false;
  }
  if (r < 0 && errno == ECHILD) {
    exited_ = true;
    return false;
  }
  return true;
}

void ChildProcess::signal(int signo) noexcept {
  if (pid_ > 0 && !exited_) kill(pid_, signo);
}

bool ChildProcess::wait(double timeout_s) {
  const int steps = static_cast<int>(timeout_s * 100.0);
  for (int i = 0; i <= steps; ++i) {
    if (!running()) return true;
    sleep_ms(10);
  }
  return !running();
}

void ChildProcess::stop(int signo, double grace_s) {
  if (!running()) return;
  signal(signo);
  if (wait(grace_s)) return;
  signal(SIGKILL);
  wait(5.0);
}

bool program_on_path(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t colon = dirs.find(':', start);
    const std::string d = dirs.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    if (!d.empty() && access((d + "/" + name).c_str(), X_OK) == 0) return true;
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return false;
}

std::string self_exe() { return "/proc/self/exe"; }

std::string read_text_file(const std::string& path) {
  std::string text;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return text;
  char buf[8192];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  std::fclose(f);
  return text;
}

Status make_dirs(const std::string& path) {
  if (path.empty()) return make_error("make_dirs: empty path");
  std::string partial;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t slash = path.find('/', start);
    partial = path.substr(0, slash == std::string::npos ? path.size() : slash);
    if (!partial.empty() && mkdir(partial.c_str(), 0755) != 0 && errno != EEXIST) {
      return make_error("cannot create directory '" + partial + "': " + std::strerror(errno));
    }
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  struct stat st {};
  if (stat(path.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    return make_error("'" + path + "' is not a directory");
  }
  return {};
}

}  // namespace adit::cli
