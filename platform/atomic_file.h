#pragma once
// AtomicFile: every output file adit writes. The bytes go to a temporary file in the
// target's folder (".NAME.tmp-XXXXXX"); every write is checked, and commit() flushes,
// fsyncs and closes with their errors checked, then renames the temporary over the target.
// So a reader sees the old file or the whole new one, never a part; on any failure (a full
// disk, /dev/full, a file-size limit) or when the object is destroyed without commit(), the
// temporary is removed and the target is untouched. Errors name the target and errno's
// reason. A target that exists and is not a regular file (/dev/stdout, /dev/full, a FIFO)
// is written in place, with the same checks.
//
// Start-up and tool use (allocates, may block on I/O); not thread-safe: one writer thread.
#include <cstdio>
#include <string>
#include <string_view>

#include "memory/expected.h"

namespace adit {

class AtomicFile {
 public:
  static Expected<AtomicFile> create(const std::string& path);
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;
  AtomicFile(const AtomicFile&) = delete;
  ~AtomicFile();  // removes the temporary unless committed

  // Appends; after the first failure every call fails with that error.
  Status write(std::string_view bytes);
  // The stdio stream, for writers that print (fprintf): their errors are caught by
  // commit(), which checks ferror() and the flush.
  std::FILE* stream() const noexcept { return file_; }
  // Flush, fsync, close, rename. Afterwards the object holds nothing.
  Status commit();
  const std::string& path() const noexcept { return path_; }

 private:
  AtomicFile() = default;
  Status fail(const char* what, int err);
  void discard() noexcept;

  std::string path_;
  std::string temp_;  // empty when writing in place
  std::FILE* file_ = nullptr;
  std::string error_;
  int slot_ = -1;  // in the signal handler's list of temporaries
};

// The whole file at once: AtomicFile::create, write, commit.
Status write_file_atomic(const std::string& path, std::string_view bytes);

// Checks before a run that `path` can be written: not a directory, its folder exists and
// takes a new file (by creating and removing a temporary there). Errors name the path and,
// when given, the option that set it ("--summary").
Status check_output_path(const std::string& path, const std::string& option = "");

// True when both paths name the same existing file (same device and inode).
bool same_file(const std::string& a, const std::string& b);

// Installs SIGINT/SIGTERM/SIGHUP handlers that remove the temporaries of every AtomicFile
// still open and then end the process by the same signal, so a command killed mid-write
// leaves no ".NAME.tmp-" file either. Commands that stop cleanly on a signal (run, table,
// profile, soak) install their own handlers over these; their AtomicFiles are then
// committed or removed by the normal path. Call once from main, before any thread starts.
void remove_temporaries_on_signal();

}  // namespace adit
