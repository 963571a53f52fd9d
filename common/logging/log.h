// Every process's log (docs/usage.md, "Logs"): one line per event with its time (UTC), the
// process's role and the level, to the console (stderr) and to OUT/logs/<role>.log of the
// trial folder, rotating. spdlog does the work; this header keeps it out of the callers.
// Until Start is called, lines go to stderr under the role "copo" at level info.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "common/status.h"

namespace copo::logging {

enum class Level { kTrace, kDebug, kInfo, kWarn, kError, kOff };

// "trace", "debug", "info", "warn", "error", "off"; anything else is refused, listing them.
StatusOr<Level> ParseLevel(std::string_view name);
// The level a process runs at: `flag` (--log-level) when given, else COPO_LOG_LEVEL, else
// info.
StatusOr<Level> LevelFrom(const std::string& flag);
const char* LevelName(Level level);
// Takes "--log-level L" or "--log-level=L" out of argv, wherever it is before "--" (for a
// command line with subcommands, whose parser would take L for a command): L, or "" when
// absent; refused when it has no value.
StatusOr<std::string> TakeLevelOption(int* argc, char** argv);
Level CurrentLevel();

// This process's role (copo, learner, worker-3), its level, and whether it writes to the
// console (a supervisor that keeps the log files turns that off for its children).
void Start(std::string_view role, Level level, bool console = true);
// Also write to DIR/NAME.log, rotating to NAME.1.log ... once it holds max_bytes; `keep`
// older files are kept. Creates DIR.
Status AddFile(const std::string& dir, const std::string& name,
               int64_t max_bytes = 10 * 1024 * 1024, int keep = 3);
// Every line is written out as it is logged (a process killed the next instant loses
// none); this only makes sure.
void Flush();

[[gnu::format(printf, 1, 2)]] void Debug(const char* format, ...);
[[gnu::format(printf, 1, 2)]] void Info(const char* format, ...);
[[gnu::format(printf, 1, 2)]] void Warn(const char* format, ...);
[[gnu::format(printf, 1, 2)]] void Error(const char* format, ...);

// A process's last word, "ROLE: error: MESSAGE": a plain line on stderr (what scripts and
// users read), and an error line in the log files.
void Refusal(std::string_view program, const std::string& message);

// Lets a repeated warning through the first `burst` times, then once per `interval_s`: a
// flood of bad messages must not fill the log. The lines it lets through carry the running
// count, so that none is lost from the tally.
class Throttle {
 public:
  explicit Throttle(int burst = 5, double interval_s = 10)
      : burst_(burst), interval_s_(interval_s) {}
  bool Pass();  // true when this occurrence is to be logged

 private:
  int burst_;
  double interval_s_;
  int64_t seen_ = 0;
  double last_s_ = -1e300;
};

}  // namespace copo::logging
