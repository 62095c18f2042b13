#include "core/annotation/annotation_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace haptoscope::annotation {

std::string lock_path_for(const std::string& session_path) { return session_path + "-annotating"; }

Result<std::unique_ptr<AnnotationLock>> AnnotationLock::try_acquire(const std::string& session_path,
                                                                    std::string& holder) {
  const std::string path = lock_path_for(session_path);
  // Lock, then check that the path still names the locked file: a releasing holder unlinks it, and a
  // lock on an unlinked file would let a third process create and lock a new one at the same time.
  for (int attempt = 0; attempt < 8; ++attempt) {
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd < 0)
      return make_error(path, "",
                        std::string("cannot create the annotation lock file: ") + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      char buf[256] = {};
      const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
      ::close(fd);
      if (err != EWOULDBLOCK) return make_error(path, "", std::string("cannot lock: ") + std::strerror(err));
      holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string("another process");
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == '\0')) holder.pop_back();
      return std::unique_ptr<AnnotationLock>();
    }
    struct stat by_fd {
    }, by_path{};
    if (::fstat(fd, &by_fd) == 0 && ::stat(path.c_str(), &by_path) == 0 && by_fd.st_ino == by_path.st_ino &&
        by_fd.st_dev == by_path.st_dev) {
      char host[128] = {};
      ::gethostname(host, sizeof(host) - 1);
      const std::string who = "pid " + std::to_string(::getpid()) + " on " + host + "\n";
      if (::ftruncate(fd, 0) == 0) (void)!::pwrite(fd, who.data(), who.size(), 0);
      return std::unique_ptr<AnnotationLock>(new AnnotationLock(path, fd));
    }
    ::close(fd);  // unlinked or replaced meanwhile: try again
  }
  return make_error(path, "", "cannot lock: the lock file keeps being replaced");
}

AnnotationLock::~AnnotationLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still holding the lock (see try_acquire)
  ::close(fd_);
}

}  // namespace haptoscope::annotation
