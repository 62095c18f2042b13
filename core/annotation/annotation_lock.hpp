#pragma once
// The advisory lock that lets one process at a time edit a session's annotations.
//
// SQLite's own locks are POSIX fcntl locks on the database file, which a process loses when it
// closes ANY descriptor of that file (e.g. a second read_session in the same process), and they
// only last for a transaction. So the editor holds flock(LOCK_EX) on a sidecar file
// "SESSION.hsession-annotating" for as long as it is open; a second editor (another process, or the
// same process through another descriptor) finds it taken and opens read-only. The sidecar holds the
// holder's pid and host for the message, and is removed on release. A stale sidecar of a killed
// process holds no lock (the kernel drops flock with the process) and is simply reused.

#include <memory>
#include <optional>
#include <string>

#include "core/common/result.hpp"

namespace haptoscope::annotation {

class AnnotationLock {
 public:
  // The lock, or nullopt with `holder` describing who holds it ("pid 1234 on host"). An error when
  // the sidecar cannot be created at all (read-only directory: then no one can edit either).
  [[nodiscard]] static Result<std::unique_ptr<AnnotationLock>> try_acquire(const std::string& session_path,
                                                                           std::string& holder);
  AnnotationLock(const AnnotationLock&) = delete;
  AnnotationLock& operator=(const AnnotationLock&) = delete;
  ~AnnotationLock();  // removes the sidecar and releases the lock

  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  AnnotationLock(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  std::string path_;
  int fd_ = -1;
};

// "SESSION-annotating".
[[nodiscard]] std::string lock_path_for(const std::string& session_path);

}  // namespace haptoscope::annotation
