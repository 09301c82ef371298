#pragma once
// Child processes for `adit profile` and `adit soak`: started with fork/exec (argv, no
// shell), stdout and stderr to files, each in its own process group so that a Ctrl-C at
// the terminal reaches only the parent, which then stops its children by PID.
// Tool use only. Thread-safety: one controlling thread.
#include <sys/types.h>

#include <string>
#include <vector>

#include "memory/expected.h"

namespace adit::cli {

class ChildProcess {
 public:
  ChildProcess() = default;
  ChildProcess(ChildProcess&& other) noexcept;
  ChildProcess& operator=(ChildProcess&& other) noexcept;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;
  // A child still running is SIGKILLed and reaped.
  ~ChildProcess();

  // argv[0] is the program (a path, or a name looked up on PATH by execvp). stdout_path /
  // stderr_path: files to create ("" = /dev/null). env: "NAME=VALUE" entries set in the
  // child on top of this process's environment. Errors name the program.
  static Expected<ChildProcess> start(const std::vector<std::string>& argv,
                                      const std::string& stdout_path,
                                      const std::string& stderr_path,
                                      const std::vector<std::string>& env = {});

  pid_t pid() const noexcept { return pid_; }
  const std::string& name() const noexcept { return name_; }
  // Reaps without blocking; true while the child has not exited.
  bool running();
  void signal(int signo) noexcept;  // to this PID only; no-op once it has exited
  // Waits up to timeout_s for the exit; false on timeout (the child keeps running).
  bool wait(double timeout_s);
  // SIGTERM (or `signo`), wait up to grace_s, then SIGKILL; reaps.
  void stop(int signo, double grace_s);
  bool exited() const noexcept { return exited_; }
  // Exit status: the code when it exited, 128 + signal when killed, -1 while running.
  int exit_code() const noexcept { return exit_code_; }
  bool killed_by_signal() const noexcept { return signaled_; }

 private:
  void record(int status) noexcept;
  pid_t pid_ = -1;
  std::string name_;
  bool exited_ = false;
  bool signaled_ = false;
  int exit_code_ = -1;
};

// True when `name` is an executable on PATH (or a path that is executable).
bool program_on_path(const std::string& name);
// This program, to start `adit run` or `adit monitor` as a child: "/proc/self/exe", which
// names the very binary that is running even after its file was rebuilt or removed (a soak
// outlives builds; the readlink of it would then end in " (deleted)" and fail to start).
std::string self_exe();
// Reads a whole text file ("" when missing).
std::string read_text_file(const std::string& path);
// Creates a directory and its parents (like mkdir -p); errors name the path.
Status make_dirs(const std::string& path);

}  // namespace adit::cli
