// The user-facing `copo` command: starts logging, registers every command (each beside its
// code, coordinator/cli.h), parses the line and runs the command named.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>
#include <vector>

#include "common/logging/log.h"
#include "common/nn/blas_bench.h"
#include "coordinator/cli.h"

#ifndef COPO_VERSION  // set from project(copo VERSION ...) in the top-level CMakeLists.txt
#define COPO_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  {
    auto flag = copo::logging::TakeLevelOption(&argc, argv);
    auto level = flag.ok() ? copo::logging::LevelFrom(flag.value()) : flag.status();
    if (!level.ok()) {
      std::fprintf(stderr, "copo: error: %s\n", level.status().message().c_str());
      return copo::ExitCode(level.status());
    }
    copo::logging::Start("copo", level.value());
  }
  // Every network this process runs (tests, renders, transplants) acts on one step's rows.
  // OpenBLAS's threads sum such products in another order than one thread does, so an
  // episode would depend on the machine's core count (and the threads spin against the
  // trainers). One thread, as the learner and the workers use.
  copo::nn::SetBlasThreads(1);
  CLI::App app{"copo: CoPO traffic simulation and multi-agent learning", "copo"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("copo ") + COPO_VERSION,
                       "print the version and exit");
  app.footer(
      "--log-level LEVEL, anywhere on the line (default: COPO_LOG_LEVEL, else info): "
      "trace, debug, info, warn, error or off");
  const std::vector<copo::coordinator::Command> commands = copo::coordinator::AddCommands(app);

  const int kUsage = copo::ExitCode(copo::Status::Invalid(""));
  if (argc < 2) {  // no command: the usage and the list of commands
    std::fputs(app.help().c_str(), stderr);
    return kUsage;
  }
  if (const std::string unknown = copo::coordinator::UnknownCommand(app, argc, argv);
      !unknown.empty()) {
    std::fprintf(stderr, "copo: error: %s\n", unknown.c_str());
    return kUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "copo: error: %s (see --help)\n", e.what());
    return kUsage;
  }

  for (const copo::coordinator::Command& command : commands) {
    if (!*command.app) continue;
    if (const copo::Status status = command.run(); !status.ok()) {
      copo::logging::Refusal("copo", status.message());
      return copo::ExitCode(status);
    }
    return 0;
  }
  return 0;
}
