// Child processes of the coordinator: start with output to a log file, poll, stop.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include "common/status.h"

namespace copo::coordinator {

// Starts argv[0] with argv, stdout and stderr appended to log_path.
StatusOr<pid_t> Spawn(const std::vector<std::string>& argv, const std::string& log_path);
// True once the child has exited; *code is its exit status (128 + signal if killed).
bool Exited(pid_t pid, int* code);
// SIGTERM, then SIGKILL after grace_ms if it is still there; reaps it.
void Stop(pid_t pid, int grace_ms = 3000);
// The folder of the running executable (to find the role executables beside it).
std::string ExecutableDir();
// The last `lines` lines of a text file (for error messages).
std::string Tail(const std::string& path, int lines);

}  // namespace copo::coordinator
