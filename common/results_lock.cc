#include "common/results_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/logging/log.h"

namespace copo {
namespace {

// "pid 1234 (copo train --out ...)" from a lock file, or "" when it holds none yet.
std::string Holder(const std::string& path) {
  std::ifstream f(path);
  std::string pid, command;
  std::getline(f, pid);
  std::getline(f, command);
  if (pid.empty()) return "";
  return "pid " + pid + (command.empty() ? "" : " (" + command + ")");
}

}  // namespace

ResultsLock& ResultsLock::operator=(ResultsLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

ResultsLock::~ResultsLock() {
  if (fd_ >= 0) ::close(fd_);
}

std::string LockPath(const std::string& dir) {
  return (std::filesystem::path(dir) / ".lock").string();
}

std::string CommandLine() {
  std::ifstream f("/proc/self/cmdline", std::ios::binary);
  std::stringstream bytes;
  bytes << f.rdbuf();
  std::string line = bytes.str();
  while (!line.empty() && line.back() == '\0') line.pop_back();
  for (char& c : line)
    if (c == '\0' || c == '\n') c = ' ';
  return line;
}

StatusOr<ResultsLock> ResultsLock::Acquire(const std::string& dir, const std::string& command) {
  const std::string path = LockPath(dir);
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Status::IoError("cannot open " + path + ": " + std::strerror(errno));
  ResultsLock lock(fd);
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK) {
      const std::string holder = Holder(path);
      return Status::Busy("results folder " + dir + " is in use by " +
                          (holder.empty() ? "another process" : holder) + "; see " + path);
    }
    // A file system without flock (some network mounts): go on unguarded rather than
    // refuse to run at all.
    logging::Warn("cannot lock %s (%s); not guarding the folder", path.c_str(),
                  std::strerror(errno));
    return lock;
  }
  const std::string text = std::to_string(::getpid()) + "\n" + command + "\n";
  if (::ftruncate(fd, 0) != 0 ||
      ::pwrite(fd, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    return Status::IoError("cannot write " + path + ": " + std::strerror(errno));
  return lock;
}

StatusOr<ResultsLock> ResultsLock::Adopt(int fd, const std::string& dir) {
  const std::string path = LockPath(dir);
  struct stat held {
  }, file{};
  if (::fstat(fd, &held) != 0)
    return Status::Invalid("--lock-fd " + std::to_string(fd) + " is not an open descriptor");
  if (::stat(path.c_str(), &file) != 0 || held.st_dev != file.st_dev || held.st_ino != file.st_ino)
    return Status::Invalid("--lock-fd " + std::to_string(fd) + " is not " + path);
  // flock on the descriptor that already holds the lock succeeds; on one that does not,
  // it fails while the real holder lives.
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const std::string holder = Holder(path);
    return Status::Busy("results folder " + dir + " is in use by " +
                        (holder.empty() ? "another process" : holder) + "; see " + path);
  }
  ::fcntl(fd, F_SETFD, FD_CLOEXEC);  // not on to this process's own children
  return ResultsLock(fd);
}

}  // namespace copo
