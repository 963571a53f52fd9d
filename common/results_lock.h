// One trial at a time in a results folder: an exclusive flock on <out>/.lock, held by the
// `copo train` that runs the trial (or by a copo-learner started by hand). The file holds
// the holder's pid and command line, for the message that refuses a second one. The kernel
// drops a flock when the last descriptor of it closes, so a holder that dies, even by
// SIGKILL, leaves the folder free.
//
// The learner that `copo train` starts is handed the supervisor's locked descriptor
// (copo-learner --lock-fd N, kept open across exec by Spawn): it adopts that lock instead
// of taking its own, which the supervisor's would refuse. A descriptor that does not hold
// the folder's lock is refused, so --lock-fd cannot be used to get around it.
#pragma once

#include <string>

#include "common/status.h"

namespace copo {

class ResultsLock {
 public:
  ResultsLock() = default;
  ResultsLock(ResultsLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  ResultsLock& operator=(ResultsLock&& other) noexcept;
  ~ResultsLock();

  // Takes the lock of `dir` (which must exist) without waiting and writes this process's
  // pid and `command` into it. Busy, naming the holder's pid, while another holds it.
  static StatusOr<ResultsLock> Acquire(const std::string& dir, const std::string& command);
  // Takes over `fd`, inherited from the supervisor; refused unless it is `dir`'s lock file
  // and holds (or can take) its lock.
  static StatusOr<ResultsLock> Adopt(int fd, const std::string& dir);

  int fd() const { return fd_; }
  bool held() const { return fd_ >= 0; }

 private:
  explicit ResultsLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// The lock file of a results folder.
std::string LockPath(const std::string& dir);
// This process's command line, for the lock file.
std::string CommandLine();

}  // namespace copo
