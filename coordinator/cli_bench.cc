// `copo bench sim`, `copo bench learner` and `copo bench train`: their options
// (coordinator/bench_*.h run them).
#include <memory>

#include "coordinator/bench_learner.h"
#include "coordinator/bench_sim.h"
#include "coordinator/bench_train.h"
#include "coordinator/cli.h"

namespace copo::coordinator {
namespace {

Command AddBenchSim(CLI::App& bench) {
  auto opt = std::make_shared<BenchSimOptions>();
  CLI::App* cmd = bench.add_subcommand("sim", "single-thread simulator throughput");
  AddScenarioOption(cmd, &opt->scenario);
  cmd->add_option("--agents", opt->agents, "num_agents (0: the scenario's default)");
  cmd->add_option("--steps", opt->steps, "env steps to time")->check(CLI::Range(1, 10000000));
  cmd->add_flag("--json", opt->json, "print one JSON object");
  return {cmd, [opt] { return RunBenchSim(*opt); }};
}

Command AddBenchLearner(CLI::App& bench) {
  auto opt = std::make_shared<BenchLearnerOptions>();
  CLI::App* cmd = bench.add_subcommand("learner", "one update at the paper's scale, and inference");
  AddAlgorithmOption(cmd, &opt->algorithm);
  cmd->add_option("--transitions", opt->transitions, "batch size")
      ->check(CLI::Range(512, 10000000));
  cmd->add_flag("--json", opt->json, "print one JSON object");
  return {cmd, [opt] { return RunBenchLearner(*opt); }};
}

Command AddBenchTrain(CLI::App& bench) {
  struct Parsed {
    BenchTrainOptions bench;
    std::vector<std::pair<std::string, std::string>> values;  // each shorthand's value
  };
  auto p = std::make_shared<Parsed>();
  CLI::App* cmd = bench.add_subcommand("train", "a real training run, end to end");
  p->values.reserve(std::size(kBenchTrainShorthands));
  for (const char* flag : kBenchTrainShorthands) {
    p->values.push_back({flag, ""});
    AddShorthandOption(cmd, *FindShorthand(flag), &p->values.back().second);
  }
  cmd->add_flag("--json", p->bench.json, "print one JSON object");
  return {cmd, [p, cmd] {
            for (const auto& [flag, value] : p->values)
              if (cmd->get_option(flag)->count() > 0) p->bench.shorthands.push_back({flag, value});
            return RunBenchTrain(p->bench);
          }};
}

}  // namespace

std::vector<Command> AddBenchCommands(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "benchmarks");
  bench->require_subcommand(1);
  return {AddBenchSim(*bench), AddBenchLearner(*bench), AddBenchTrain(*bench)};
}

}  // namespace copo::coordinator
