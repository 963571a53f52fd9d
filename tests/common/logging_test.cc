// common/logging: the level names and where they come from, the rotating files, the
// throttle, and a process's last word.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/logging/log.h"
#include "tests/temp_dir.h"

namespace copo::logging {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> Lines(const fs::path& path) {
  std::ifstream f(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(f, line);) lines.push_back(line);
  return lines;
}

// "[YYYY-MM-DDTHH:MM:SS.mmmZ] [role] [": the time in UTC, then the role. (No std::regex:
// GCC 12's warns under the sanitizers.)
bool HasTimeAndRole(const std::string& line, const std::string& role) {
  const std::string time = "[dddd-dd-ddTdd:dd:dd.dddZ] ";  // d: a digit
  if (line.size() < time.size()) return false;
  for (size_t i = 0; i < time.size(); ++i)
    if (time[i] == 'd' ? !std::isdigit(static_cast<unsigned char>(line[i])) : line[i] != time[i])
      return false;
  return line.compare(time.size(), role.size() + 4, "[" + role + "] [") == 0;
}

TEST(LoggingTest, LevelsByNameAndUnknownOnesListTheValid) {
  EXPECT_EQ(ParseLevel("debug").value(), Level::kDebug);
  EXPECT_EQ(ParseLevel("off").value(), Level::kOff);
  const auto bad = ParseLevel("verbose");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(),
            "unknown log level 'verbose' (valid: trace, debug, info, warn, error, off)");
  EXPECT_FALSE(ParseLevel("INFO").ok());  // one spelling per level
}

TEST(LoggingTest, TheFlagWinsOverTheEnvironment) {
  ::setenv("COPO_LOG_LEVEL", "error", 1);
  EXPECT_EQ(LevelFrom("").value(), Level::kError);
  EXPECT_EQ(LevelFrom("trace").value(), Level::kTrace);
  ::setenv("COPO_LOG_LEVEL", "shout", 1);
  EXPECT_EQ(LevelFrom("").status().message(),
            "unknown log level 'shout' (valid: trace, debug, info, warn, error, off) in "
            "COPO_LOG_LEVEL");
  ::unsetenv("COPO_LOG_LEVEL");
  EXPECT_EQ(LevelFrom("").value(), Level::kInfo);
}

TEST(LoggingTest, TakesTheLevelOptionFromAnywhereBeforeDashDash) {
  std::vector<std::string> words = {"copo", "train", "--log-level", "debug", "--steps",
                                    "9",    "--",    "--log-level", "x"};
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  int argc = static_cast<int>(words.size());
  EXPECT_EQ(TakeLevelOption(&argc, argv.data()).value(), "debug");
  ASSERT_EQ(argc, 7);
  EXPECT_STREQ(argv[2], "--steps");
  EXPECT_STREQ(argv[5], "--log-level");  // after "--": an argument, kept
  EXPECT_EQ(argv[7], nullptr);

  std::string a0 = "copo", a1 = "--log-level=warn", a2 = "settings";
  char* eq[] = {a0.data(), a1.data(), a2.data(), nullptr};
  argc = 3;
  EXPECT_EQ(TakeLevelOption(&argc, eq).value(), "warn");
  EXPECT_EQ(argc, 2);
  std::string b1 = "--log-level";
  char* missing[] = {a0.data(), a2.data(), b1.data(), nullptr};
  argc = 3;
  EXPECT_FALSE(TakeLevelOption(&argc, missing).ok());
}

TEST(LoggingTest, LinesCarryTimeRoleAndLevelAndTheLevelFilters) {
  copo::testing::TempDir dir;
  Start("tester", Level::kInfo, /*console=*/false);
  ASSERT_TRUE(AddFile(dir.str(), "tester").ok());
  Debug("hidden %d", 1);
  Info("shown %d", 2);
  Warn("a warning with %s", "text");
  Refusal("copo-tester", "it went wrong");
  const auto lines = Lines(dir.path() / "tester.log");
  ASSERT_EQ(lines.size(), 3u);
  for (const auto& l : lines) EXPECT_TRUE(HasTimeAndRole(l, "tester")) << l;
  EXPECT_NE(lines[0].find("[info] shown 2"), std::string::npos);
  EXPECT_NE(lines[1].find("[warning] a warning with text"), std::string::npos);
  EXPECT_NE(lines[2].find("[error] copo-tester: error: it went wrong"), std::string::npos);
}

TEST(LoggingTest, TheFileRotatesKeepingTheNewestLines) {
  copo::testing::TempDir dir;
  Start("rotor", Level::kInfo, /*console=*/false);
  ASSERT_TRUE(AddFile(dir.str(), "rotor", /*max_bytes=*/4096, /*keep=*/2).ok());
  const std::string pad(100, 'x');
  for (int i = 0; i < 1000; ++i) Info("line %04d %s", i, pad.c_str());
  EXPECT_TRUE(fs::exists(dir.path() / "rotor.1.log"));
  EXPECT_TRUE(fs::exists(dir.path() / "rotor.2.log"));
  EXPECT_FALSE(fs::exists(dir.path() / "rotor.3.log"));  // only `keep` older files
  for (const char* f : {"rotor.log", "rotor.1.log", "rotor.2.log"})
    EXPECT_LE(fs::file_size(dir.path() / f), 4096u) << f;
  const auto newest = Lines(dir.path() / "rotor.log");
  ASSERT_FALSE(newest.empty());
  EXPECT_NE(newest.back().find("line 0999"), std::string::npos);
}

TEST(LoggingTest, ByDefaultTenMebibytesAndThreeOlderFiles) {
  copo::testing::TempDir dir;
  Start("learner", Level::kInfo, /*console=*/false);
  ASSERT_TRUE(AddFile(dir.str(), "learner").ok());
  const std::string block(64 * 1024, 'y');
  for (int i = 0; i < 800; ++i) Info("%s", block.c_str());  // 50 MiB
  for (const char* f : {"learner.log", "learner.1.log", "learner.2.log", "learner.3.log"}) {
    ASSERT_TRUE(fs::exists(dir.path() / f)) << f;
    EXPECT_LE(fs::file_size(dir.path() / f), 10u << 20) << f;
    if (std::string(f) != "learner.log") {
      EXPECT_GT(fs::file_size(dir.path() / f), 9u << 20) << f;
    }
  }
  EXPECT_FALSE(fs::exists(dir.path() / "learner.4.log"));
}

TEST(LoggingTest, AFolderThatCannotBeWrittenIsAnErrorNotACrash) {
  copo::testing::TempDir dir;
  std::ofstream(dir.path() / "file") << "x";
  const Status s = AddFile((dir.path() / "file").string(), "learner");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("cannot write the log"), std::string::npos) << s.message();
}

TEST(LoggingTest, TheThrottleLetsABurstThroughThenOneAnInterval) {
  Throttle t(/*burst=*/3, /*interval_s=*/3600);
  int passed = 0;
  for (int i = 0; i < 1000; ++i) passed += t.Pass();
  EXPECT_EQ(passed, 3);
  Throttle quick(/*burst=*/1, /*interval_s=*/0);
  EXPECT_TRUE(quick.Pass());
  EXPECT_TRUE(quick.Pass());  // the interval has passed
}

}  // namespace
}  // namespace copo::logging
