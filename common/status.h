// Status and StatusOr: how errors cross module boundaries (config, files, sockets).
// Programmer errors use assertions instead.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace copo {

class Status {
 public:
  Status() = default;
  static Status Ok() { return Status(); }
  static Status Invalid(std::string msg) { return Status(Code::kInvalidArgument, std::move(msg)); }
  static Status NotFound(std::string msg) { return Status(Code::kNotFound, std::move(msg)); }
  static Status IoError(std::string msg) { return Status(Code::kIoError, std::move(msg)); }
  // The other side does not fit this trial (schema, observation size, keys): retrying
  // the same thing cannot help.
  static Status Refused(std::string msg) { return Status(Code::kRefused, std::move(msg)); }
  // A peer is not there (a learner not heard from, a socket timeout): a restart may help.
  static Status Unavailable(std::string msg) { return Status(Code::kUnavailable, std::move(msg)); }
  // Stopped by a signal before the work was done.
  static Status Interrupted(std::string msg) { return Status(Code::kInterrupted, std::move(msg)); }
  // Stored data is damaged (a checksum or parse failure).
  static Status Corrupt(std::string msg) { return Status(Code::kCorrupt, std::move(msg)); }
  // Held by someone else (a results folder locked by a running trial).
  static Status Busy(std::string msg) { return Status(Code::kBusy, std::move(msg)); }

  enum class Code {
    kOk,
    kInvalidArgument,
    kNotFound,
    kIoError,
    kRefused,
    kUnavailable,
    kInterrupted,
    kCorrupt,
    kBusy
  };

  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  bool IsInvalid() const { return code_ == Code::kInvalidArgument; }
  bool IsNotFound() const { return code_ == Code::kNotFound; }
  bool IsIoError() const { return code_ == Code::kIoError; }
  bool IsRefused() const { return code_ == Code::kRefused; }
  bool IsUnavailable() const { return code_ == Code::kUnavailable; }
  bool IsInterrupted() const { return code_ == Code::kInterrupted; }
  bool IsCorrupt() const { return code_ == Code::kCorrupt; }
  bool IsBusy() const { return code_ == Code::kBusy; }
  const std::string& message() const { return message_; }
  // "invalid argument", "not found", ...: for logs.
  const char* kind() const;

 private:
  Status(Code code, std::string msg) : code_(code), message_(std::move(msg)) {}
  Code code_ = Code::kOk;
  std::string message_;
};

// One process exit code per kind of failure, the same for every copo executable, so that a
// supervisor can tell "refused: do not restart" (3) from "the learner went away" (6).
// 1 is a crash (an exception, an assertion); above 128, killed by signal N - 128.
namespace exit_code {
inline constexpr int kOk = 0;
inline constexpr int kCrash = 1;
inline constexpr int kInvalid = 2;
inline constexpr int kRefused = 3;
inline constexpr int kNotFound = 4;
inline constexpr int kIoError = 5;
inline constexpr int kUnavailable = 6;
inline constexpr int kInterrupted = 7;
inline constexpr int kCorrupt = 8;
inline constexpr int kBusy = 9;
}  // namespace exit_code
int ExitCode(const Status& s);
// The kind an exit code stands for (the inverse of ExitCode; "exit N" when it is none).
std::string ExitKind(int code);

inline const char* Status::kind() const {
  switch (code_) {
    case Code::kOk:
      return "ok";
    case Code::kInvalidArgument:
      return "invalid argument";
    case Code::kNotFound:
      return "not found";
    case Code::kIoError:
      return "I/O error";
    case Code::kRefused:
      return "refused";
    case Code::kUnavailable:
      return "unavailable";
    case Code::kInterrupted:
      return "interrupted";
    case Code::kCorrupt:
      return "corrupt";
    case Code::kBusy:
      return "busy";
  }
  return "unknown";
}

inline int ExitCode(const Status& s) {
  switch (s.code()) {
    case Status::Code::kOk:
      return exit_code::kOk;
    case Status::Code::kInvalidArgument:
      return exit_code::kInvalid;
    case Status::Code::kRefused:
      return exit_code::kRefused;
    case Status::Code::kNotFound:
      return exit_code::kNotFound;
    case Status::Code::kIoError:
      return exit_code::kIoError;
    case Status::Code::kUnavailable:
      return exit_code::kUnavailable;
    case Status::Code::kInterrupted:
      return exit_code::kInterrupted;
    case Status::Code::kCorrupt:
      return exit_code::kCorrupt;
    case Status::Code::kBusy:
      return exit_code::kBusy;
  }
  return exit_code::kCrash;
}

inline std::string ExitKind(int code) {
  static const char* const kinds[] = {"ok",        "failure",   "invalid argument", "refused",
                                      "not found", "I/O error", "unavailable",      "interrupted",
                                      "corrupt",   "busy"};
  if (code >= 0 && code < 10) return kinds[code];
  if (code > 128) return "killed by signal " + std::to_string(code - 128);
  return "exit " + std::to_string(code);
}

// Holds either a value or a non-ok Status.
template <typename T>
class StatusOr {
 public:
  StatusOr(T value) : value_(std::move(value)) {}          // NOLINT: implicit by design
  StatusOr(Status status) : status_(std::move(status)) {}  // NOLINT: implicit by design

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  T& value() { return *value_; }
  const T& value() const { return *value_; }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  T& operator*() { return *value_; }
  const T& operator*() const { return *value_; }

 private:
  std::optional<T> value_;
  Status status_;
};

}  // namespace copo
