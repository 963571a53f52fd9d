// `copo eval` and `copo render`: their options (coordinator/commands.h runs them).
#include <memory>

#include "coordinator/cli.h"
#include "coordinator/commands.h"

namespace copo::coordinator {

Command AddEvalCommand(CLI::App& app) {
  auto opt = std::make_shared<EvalOptions>();
  CLI::App* cmd =
      app.add_subcommand("eval", "run whole episodes and print the test metrics of docs/spec.md 3");
  AddScenarioOption(cmd, &opt->scenario, "default with --checkpoint: its");
  AddPopulationOptions(cmd, opt.get());
  cmd->add_option("--heuristic-fraction", opt->heuristic_fraction,
                  "with --checkpoint: this share of the agents driven by the heuristic");
  cmd->add_option("--lcf", opt->lcf_degrees,
                  "with --checkpoint: every agent's LCF, degrees (paper Fig. 3)");
  cmd->add_flag("--cross-scenario", opt->cross_scenario,
                "with --checkpoint and --env: test the population in another scenario");
  cmd->add_option("--episodes", opt->episodes, "test episodes (stochastic actions)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--seed", opt->seed, "seed of the first episode (then seed + 1, ...)")
      ->check(IntegerIn(0, kMaxSeed));
  cmd->add_option("--agents", opt->agents, "num_agents (0: the scenario's default)");
  cmd->add_flag("--json", opt->json, "one JSON object per episode and a summary");
  cmd->add_option("--csv", opt->csv, "also write one row per episode, then mean and std");
  cmd->add_option("--agents-csv", opt->agents_csv,
                  "also write one row per agent: spawn, route, end event, place and step, "
                  "and a crash's nearest other car");
  cmd->add_flag("--reference-stats", opt->reference_stats,
                "also print how often MetaDrive's reference lane is not the route road's "
                "nearest lane, and which lanes it takes");
  return {cmd, [opt] { return RunEval(*opt); }};
}

Command AddRenderCommand(CLI::App& app) {
  auto opt = std::make_shared<RenderCommandOptions>();
  CLI::App* cmd = app.add_subcommand("render", "draw one episode: trajectories PNG, optional MP4");
  AddScenarioOption(cmd, &opt->scenario, "default with --checkpoint: its");
  AddPopulationOptions(cmd, opt.get());
  cmd->add_flag("--cross-scenario", opt->cross_scenario,
                "with --checkpoint and --env: draw the population in another scenario");
  cmd->add_option("--seed", opt->seed, "episode seed")->check(IntegerIn(0, kMaxSeed));
  cmd->add_option("--agents", opt->agents, "num_agents (0: the scenario's default)");
  cmd->add_option("--out", opt->png, "trajectories picture (.png)")->required();
  cmd->add_option("--video", opt->mp4, "also write the episode as a video (.mp4)");
  cmd->add_option("--snapshot", opt->snapshot_png,
                  "also write the 25-past / 25-future view at --snapshot-step (.png)");
  cmd->add_option("--snapshot-step", opt->snapshot_step, "step of the snapshot view");
  cmd->add_option("--max-steps", opt->max_steps,
                  "stop the episode after this many env steps (0: run it whole)");
  return {cmd, [opt] { return RunRender(*opt); }};
}

}  // namespace copo::coordinator
