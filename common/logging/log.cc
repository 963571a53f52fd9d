#include "common/logging/log.h"

#include <spdlog/logger.h>
#include <spdlog/sinks/rotating_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <vector>

namespace copo::logging {
namespace {

// ISO 8601 in UTC, so that the lines of processes on different machines sort together.
constexpr const char* kPattern = "[%Y-%m-%dT%H:%M:%S.%eZ] [%n] [%^%l%$] %v";
constexpr const char* kLevelList = "trace, debug, info, warn, error, off";

struct State {
  std::mutex mu;
  std::string role = "copo";
  bool console = true;
  std::atomic<Level> level{Level::kInfo};
  std::shared_ptr<spdlog::sinks::sink> console_sink;
  std::vector<std::pair<std::string, std::shared_ptr<spdlog::sinks::sink>>> files;
  std::shared_ptr<spdlog::logger> all, files_only;  // rebuilt when the sinks change
};

State& state() {
  static State* s = new State;  // never destroyed: threads may log while the process exits
  return *s;
}

spdlog::level::level_enum ToSpd(Level l) {
  switch (l) {
    case Level::kTrace:
      return spdlog::level::trace;
    case Level::kDebug:
      return spdlog::level::debug;
    case Level::kInfo:
      return spdlog::level::info;
    case Level::kWarn:
      return spdlog::level::warn;
    case Level::kError:
      return spdlog::level::err;
    case Level::kOff:
      return spdlog::level::off;
  }
  return spdlog::level::info;
}

// Under s.mu.
void Rebuild(State& s) {
  if (!s.console_sink) s.console_sink = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  std::vector<spdlog::sink_ptr> all, files;
  if (s.console) all.push_back(s.console_sink);
  for (const auto& [path, sink] : s.files) {
    all.push_back(sink);
    files.push_back(sink);
  }
  for (auto* logger : {&s.all, &s.files_only}) {
    *logger =
        std::make_shared<spdlog::logger>(s.role, logger == &s.all ? all.begin() : files.begin(),
                                         logger == &s.all ? all.end() : files.end());
    (*logger)->set_pattern(kPattern, spdlog::pattern_time_type::utc);
    (*logger)->set_level(ToSpd(s.level.load()));
    // Every line reaches its file at once: a process killed the next instant loses none.
    (*logger)->flush_on(spdlog::level::trace);
  }
}

std::shared_ptr<spdlog::logger> Logger(bool files_only = false) {
  State& s = state();
  std::lock_guard<std::mutex> lock(s.mu);
  if (!s.all) {
    // Not started (a library user, such as the Python module): stderr, COPO_LOG_LEVEL if valid.
    if (auto l = LevelFrom(""); l.ok()) s.level = l.value();
    Rebuild(s);
  }
  return files_only ? s.files_only : s.all;
}

void Write(Level level, const char* format, va_list args) {
  if (level < state().level.load(std::memory_order_relaxed)) return;
  char small[512];
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(small, sizeof small, format, copy);
  va_end(copy);
  if (n < 0) return;
  std::string text;
  if (static_cast<size_t>(n) < sizeof small) {
    text.assign(small, static_cast<size_t>(n));
  } else {
    text.resize(static_cast<size_t>(n) + 1);
    std::vsnprintf(text.data(), text.size(), format, args);
    text.resize(static_cast<size_t>(n));
  }
  Logger()->log(ToSpd(level), "{}", text);
}

}  // namespace

StatusOr<Level> ParseLevel(std::string_view name) {
  static const std::pair<std::string_view, Level> kNames[] = {
      {"trace", Level::kTrace}, {"debug", Level::kDebug}, {"info", Level::kInfo},
      {"warn", Level::kWarn},   {"error", Level::kError}, {"off", Level::kOff}};
  for (const auto& [n, l] : kNames)
    if (n == name) return l;
  return Status::Invalid("unknown log level '" + std::string(name) + "' (valid: " + kLevelList +
                         ")");
}

StatusOr<Level> LevelFrom(const std::string& flag) {
  if (!flag.empty()) return ParseLevel(flag);
  const char* env = std::getenv("COPO_LOG_LEVEL");
  if (env == nullptr || *env == '\0') return Level::kInfo;
  auto l = ParseLevel(env);
  if (!l.ok()) return Status::Invalid(l.status().message() + " in COPO_LOG_LEVEL");
  return l;
}

StatusOr<std::string> TakeLevelOption(int* argc, char** argv) {
  constexpr std::string_view kOption = "--log-level";
  std::string value;
  int out = 1;
  bool done = false;  // after "--" everything is an argument
  for (int i = 1; i < *argc; ++i) {
    const std::string_view word = argv[i];
    if (!done && word == "--") done = true;
    if (!done && word == kOption) {
      if (i + 1 >= *argc)
        return Status::Invalid("--log-level needs a level (valid: " + std::string(kLevelList) +
                               ")");
      value = argv[++i];
      continue;
    }
    if (!done && word.substr(0, kOption.size() + 1) == "--log-level=") {
      value = std::string(word.substr(kOption.size() + 1));
      if (value.empty())
        return Status::Invalid("--log-level needs a level (valid: " + std::string(kLevelList) +
                               ")");
      continue;
    }
    argv[out++] = argv[i];
  }
  argv[out] = nullptr;
  *argc = out;
  return value;
}

const char* LevelName(Level level) {
  switch (level) {
    case Level::kTrace:
      return "trace";
    case Level::kDebug:
      return "debug";
    case Level::kInfo:
      return "info";
    case Level::kWarn:
      return "warn";
    case Level::kError:
      return "error";
    case Level::kOff:
      return "off";
  }
  return "info";
}

Level CurrentLevel() { return state().level.load(); }

void Start(std::string_view role, Level level, bool console) {
  State& s = state();
  std::lock_guard<std::mutex> lock(s.mu);
  s.role = std::string(role);
  s.level = level;
  s.console = console;
  Rebuild(s);
}

Status AddFile(const std::string& dir, const std::string& name, int64_t max_bytes, int keep) {
  const std::string path = (std::filesystem::path(dir) / (name + ".log")).string();
  State& s = state();
  std::lock_guard<std::mutex> lock(s.mu);
  for (const auto& [p, sink] : s.files)
    if (p == path) return Status::Ok();
  try {
    // create_directories here: spdlog would make them too, but say nothing useful if not.
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    auto sink = std::make_shared<spdlog::sinks::rotating_file_sink_mt>(
        path, static_cast<size_t>(std::max<int64_t>(1, max_bytes)),
        static_cast<size_t>(std::max(0, keep)));
    s.files.emplace_back(path, std::move(sink));
  } catch (const spdlog::spdlog_ex& e) {
    return Status::IoError("cannot write the log " + path + ": " + e.what());
  }
  Rebuild(s);
  return Status::Ok();
}

void Flush() { Logger()->flush(); }

#define COPO_LOG_AT(level)    \
  va_list args;               \
  va_start(args, format);     \
  Write(level, format, args); \
  va_end(args)

void Debug(const char* format, ...) { COPO_LOG_AT(Level::kDebug); }
void Info(const char* format, ...) { COPO_LOG_AT(Level::kInfo); }
void Warn(const char* format, ...) { COPO_LOG_AT(Level::kWarn); }
void Error(const char* format, ...) { COPO_LOG_AT(Level::kError); }
#undef COPO_LOG_AT

void Refusal(std::string_view program, const std::string& message) {
  std::fprintf(stderr, "%.*s: error: %s\n", static_cast<int>(program.size()), program.data(),
               message.c_str());
  std::fflush(stderr);
  if (state().level.load() <= Level::kError)
    Logger(/*files_only=*/true)->error("{}: error: {}", program, message);
}

bool Throttle::Pass() {
  const double now =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  if (++seen_ > burst_ && now - last_s_ < interval_s_) return false;
  last_s_ = now;
  return true;
}

}  // namespace copo::logging
