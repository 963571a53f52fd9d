// The command line of `copo`: each command registers its own options beside the code that
// runs it (coordinator/cli_*.cc) and hands back how to run it once parsed, so that main
// only starts logging, registers, parses and dispatches.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/status.h"
#include "coordinator/commands.h"
#include "coordinator/launcher.h"
#include "coordinator/shorthands.h"

namespace copo::coordinator {

// One command as registered: its CLI11 subcommand (true once the user named it) and what
// runs it with the options parsed into it.
struct Command {
  CLI::App* app = nullptr;
  std::function<Status()> run;
};

// Every command of `copo`, in the order --help lists them.
std::vector<Command> AddCommands(CLI::App& app);

// The registration of each command (coordinator/cli_*.cc).
Command AddEvalCommand(CLI::App& app);
Command AddRenderCommand(CLI::App& app);
Command AddTrainCommand(CLI::App& app);
Command AddExportCommand(CLI::App& app);
Command AddTransplantCommand(CLI::App& app);
Command AddSweepCommand(CLI::App& app);
Command AddExperimentCommand(CLI::App& app);
Command AddPlotCommand(CLI::App& app);
Command AddSettingsCommand(CLI::App& app);
Command AddKeygenCommand(CLI::App& app);
Command AddReplayCommand(CLI::App& app);
// `copo bench` and its subcommands sim, learner and train.
std::vector<Command> AddBenchCommands(CLI::App& app);

// The words before the first option name commands (`copo bench sim ...`): an unknown one
// is refused with the nearest command's name, before CLI11 would call it an unexpected
// argument. Empty when every such word is a command.
std::string UnknownCommand(CLI::App& app, int argc, char** argv);

// Options and checks that several commands share.

// A whole number in lo .. hi, checked on the text: CLI11 itself clamps a value beyond the
// type's range (strtoll) and wraps a negative one into an unsigned option.
CLI::Validator IntegerIn(int64_t lo, uint64_t hi);
inline constexpr uint64_t kMaxSeed = UINT64_MAX;
// A name from a registry (sim::ScenarioNames(), learner::AlgorithmNames()): anything else is
// refused as "unknown WHAT 'x' (did you mean 'y'?); valid: ...".
CLI::Validator NameIn(const std::string& what, const std::vector<std::string>& names);
// --env: a scenario of the registry (sim/scenario.h), its help listing them, then `note`.
CLI::Option* AddScenarioOption(CLI::App* cmd, std::string* scenario, const std::string& note = "");
// --algo: an algorithm of the traits table (learner/algorithm.h), its help listing them.
CLI::Option* AddAlgorithmOption(CLI::App* cmd, std::string* algorithm);
// A shorthand of the trial's settings (coordinator/shorthands.h) as a flag; one that names
// a registry's entry (--env, --algo) is checked against it.
CLI::Option* AddShorthandOption(CLI::App* cmd, const Shorthand& s, std::string* value);
// What drives the agents and the world it drives in (eval, render): --policy (a built-in
// policy, rollout_worker/policy.h, its help listing them), --checkpoint, --policy-npz and
// the world options.
void AddPopulationOptions(CLI::App* cmd, PopulationSource* src);
// Where the trials of an experiment or a sweep run (coordinator/launcher.h).
void AddLaunchOptions(CLI::App* cmd, LaunchOptions* launch);

}  // namespace copo::coordinator
