// Child processes of the coordinator: start with output to a log file, poll, stop; and the
// stop signals (SIGINT, SIGTERM, SIGHUP) a supervisor turns into a clean shutdown.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include "common/status.h"

namespace copo::coordinator {

// Starts argv[0] with argv, stdout and stderr appended to log_path. The child leads its own
// process group (a Ctrl-C at the terminal reaches only the supervisor, which stops its
// children in order) and gets SIGTERM when the supervisor dies, however it dies.
// keep_fd >= 0: that descriptor stays open in the child (the results lock, to the learner).
StatusOr<pid_t> Spawn(const std::vector<std::string>& argv, const std::string& log_path,
                      int keep_fd = -1);
// True once the child has exited; *code is its exit status (128 + signal if killed).
bool Exited(pid_t pid, int* code);
// SIGTERM to the child's group, then SIGKILL after grace_ms if it is still there; reaps it.
// Returns its exit status as Exited does (-1 if it had been reaped already).
int Stop(pid_t pid, int grace_ms = 3000);
// The folder of the running executable (to find the role executables beside it).
std::string ExecutableDir();
// The last `lines` lines of a text file (for error messages).
std::string Tail(const std::string& path, int lines);
// A failure of the kind a child's exit code stands for (common/status.h's ExitCode);
// 1, 127 and deaths by signal have no kind of their own and read as unavailable.
Status StatusOfExit(int code, const std::string& message);
// Runs a command (argv[0] looked up on PATH) to its end, stdin from /dev/null; its exit
// status (128 + signal; -1 when it could not start), stdout and stderr.
struct CommandResult {
  int code = -1;
  std::string out, err;
};
CommandResult RunCommand(const std::vector<std::string>& argv);
// The full path of a program on PATH, or "" when there is none.
std::string FindOnPath(const std::string& program);

// A word for a shell command line: quoted when it holds anything but safe characters.
std::string ShellQuote(const std::string& word);

// While one of these lives, SIGINT, SIGTERM and SIGHUP only set a flag that the
// supervisor's loop polls (StopSignal), so it can stop its children in order; the previous
// handlers come back when it goes.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};
// The stop signal received (0: none yet).
int StopSignal();
// "SIGTERM", "SIGINT", ...
std::string SignalName(int sig);

}  // namespace copo::coordinator
