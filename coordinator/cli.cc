#include "coordinator/cli.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>

#include "common/strings.h"
#include "learner/algorithm.h"
#include "rollout_worker/policy.h"
#include "sim/scenario.h"

namespace copo::coordinator {

std::vector<Command> AddCommands(CLI::App& app) {
  std::vector<Command> commands = {
      AddEvalCommand(app),       AddRenderCommand(app),     AddTrainCommand(app),
      AddExportCommand(app),     AddTransplantCommand(app), AddSweepCommand(app),
      AddExperimentCommand(app), AddPlotCommand(app),       AddSettingsCommand(app),
      AddKeygenCommand(app),     AddReplayCommand(app),
  };
  for (Command& c : AddBenchCommands(app)) commands.push_back(std::move(c));
  return commands;
}

std::string UnknownCommand(CLI::App& app, int argc, char** argv) {
  CLI::App* at = &app;
  std::string path = "copo";
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') continue;
    const auto subcommands = at->get_subcommands([](CLI::App*) { return true; });
    if (subcommands.empty()) break;  // a command's own arguments from here on
    CLI::App* next = nullptr;
    std::vector<std::string> names;
    for (CLI::App* sub : subcommands) {
      names.push_back(sub->get_name());
      if (names.back() == word) next = sub;
    }
    if (next) {
      at = next;
      path += " " + word;
      continue;
    }
    std::string message = "unknown command '" + word + "'";
    if (path != "copo") message = "unknown '" + path + "' command '" + word + "'";
    const std::string nearest = NearestName(word, names);
    if (!nearest.empty())
      message += " (did you mean '" + nearest + "'?)";
    else
      message += " (commands: " + JoinNames(names) + ")";
    return message;
  }
  return "";
}

CLI::Validator IntegerIn(int64_t lo, uint64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        const std::string range = std::to_string(lo) + " .. " + std::to_string(hi);
        const bool negative = !text.empty() && text[0] == '-';
        const size_t digits = negative ? 1 : 0;
        if (text.size() == digits ||
            text.find_first_not_of("0123456789", digits) != std::string::npos)
          return "'" + text + "' is not a whole number in " + range;
        errno = 0;
        bool in_range;
        if (negative) {
          const long long v = std::strtoll(text.c_str(), nullptr, 10);
          in_range = errno != ERANGE && v >= lo;
        } else {
          const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
          in_range = errno != ERANGE && v <= hi && (lo <= 0 || v >= static_cast<uint64_t>(lo));
        }
        return in_range ? "" : text + " is out of range " + range;
      },
      "INT in " + std::to_string(lo) + " .. " + std::to_string(hi));
}

CLI::Validator NameIn(const std::string& what, const std::vector<std::string>& names) {
  // No description: the option's help lists the names itself.
  return CLI::Validator(
      [what, names](std::string& text) -> std::string {
        if (std::find(names.begin(), names.end(), text) != names.end()) return "";
        return UnknownName(what, text, names);
      },
      "");
}

CLI::Option* AddScenarioOption(CLI::App* cmd, std::string* scenario, const std::string& note) {
  const std::vector<std::string> names = sim::ScenarioNames();
  return cmd
      ->add_option("--env", *scenario,
                   "scenario: " + JoinNames(names) + (note.empty() ? "" : " (" + note + ")"))
      ->check(NameIn("scenario", names));
}

CLI::Option* AddAlgorithmOption(CLI::App* cmd, std::string* algorithm) {
  const std::vector<std::string> names = learner::AlgorithmNames();
  return cmd->add_option("--algo", *algorithm, "algorithm: " + JoinNames(names))
      ->check(NameIn("algorithm", names));
}

CLI::Option* AddShorthandOption(CLI::App* cmd, const Shorthand& s, std::string* value) {
  CLI::Option* option = cmd->add_option(s.flag, *value, s.help)->type_name(s.value_name);
  if (s.names) option->check(NameIn(s.names_what, s.names()));
  return option;
}

void AddPopulationOptions(CLI::App* cmd, PopulationSource* src) {
  // --policy is checked where the policy is made (coordinator/commands.cc), with the names.
  std::string names;
  for (const std::string& name : worker::BuiltinPolicyNames())
    names += (names.empty() ? "" : " | ") + name;
  cmd->add_option("--policy", src->policy, names);
  cmd->add_option("--checkpoint", src->checkpoint,
                  "a results folder: its trained population drives every agent");
  cmd->add_option("--policy-npz", src->policy_npz,
                  "a .npz policy (CoPO-repo TensorFlow or torch layout, or copo export)");
  cmd->add_option("--lcf-mean", src->lcf_mean,
                  "with a CoPO .npz: every agent's LCF, phi units (1 = 90 deg; default: the "
                  "file's copo/lcf_mean, else the authors' published mean for their file, "
                  "else 0)");
  cmd->add_option("--lcf-std", src->lcf_std,
                  "with a CoPO .npz: draw each agent's LCF from N(mean, std) instead");
  cmd->add_option("--world", src->world,
                  "metadrive (0.2.5), pgdrive2021 (pgdrive's multi-agent envs of mid 2021, where "
                  "the CoPO authors' populations learned: its ego-state encoding, vehicle, "
                  "per-agent toll counter and rules), or auto (a .npz's markers, else "
                  "pgdrive2021; a checkpoint's trial settings)")
      ->check(CLI::IsMember(WorldVersionNames()));
  cmd->add_option("--obs-encoding", src->obs_encoding,
                  "only the ego-state encoding: metadrive (0.2.5) or pgdrive2021, over --world; "
                  "auto: the world's")
      ->check(CLI::IsMember(WorldVersionNames()));
  cmd->add_option("--vehicle", src->vehicle,
                  "only the vehicle: metadrive (0.2.5) or pgdrive2021, over --world; auto: the "
                  "world's")
      ->check(CLI::IsMember(WorldVersionNames()));
  cmd->add_option("--rules", src->rules,
                  "only the rules (env.pgdrive_2021_rules: speed reward, slot jitter, lane "
                  "heading test, line width, parking spaces): metadrive (0.2.5) or pgdrive2021, "
                  "over --world; auto: the world's")
      ->check(CLI::IsMember(WorldVersionNames()));
  cmd->add_option("--line-cut", src->line_cut,
                  "only the lane-line boxes (env.pgdrive_2021_line_cut): pgdrive2021 (pgdrive's "
                  "before 2021-07-29: straight broken lines unbroken) or metadrive (both "
                  "worlds' default); auto: the population's")
      ->check(CLI::IsMember(WorldVersionNames()));
  cmd->add_option("--env-set", src->env_set,
                  "FIELD=VALUE: an env setting over the world (repeatable), e.g. "
                  "reference_lane_nearest=true");
  cmd->add_option("--lidar-mask", src->lidar_mask,
                  "only the lidar (env.lidar_cast_every_beam): metadrive (MetaDrive 0.2.5's "
                  "detector mask, pgdrive's in the world of 2021: booths half seen) or "
                  "every-beam (copo's before issue 22); auto: the population's")
      ->check(CLI::IsMember(LidarMaskNames()));
  cmd->add_option("--parking-spaces", src->parking_spaces,
                  "only the Parking Lot's spaces (env.parking_space_reserve_on_spawn): metadrive "
                  "(held only as destinations) or copo (a starting car holds its space; before "
                  "issue 22); auto: the population's")
      ->check(CLI::IsMember(ParkingSpacesNames()));
}

void AddLaunchOptions(CLI::App* cmd, LaunchOptions* l) {
  cmd->add_option("--launcher", l->launcher,
                  "local (here, the default), slurm (a job array of the trials not yet done, "
                  "then a report job) or k8s (an Indexed Job, printed with --dry-run); "
                  "deploy/README.md")
      ->check(CLI::IsMember(LauncherNames()));
  cmd->add_option("--partition", l->partition, "slurm: the partition of every job");
  cmd->add_option("--max-concurrent", l->max_concurrent,
                  "slurm, k8s: trials running at once (0: as many as the cluster gives)")
      ->check(CLI::Range(0, 100000));
  cmd->add_option("--time", l->time_limit, "slurm: each task's time limit (sbatch --time)");
  cmd->add_option("--slurm-arg", l->slurm_args,
                  "slurm: one more sbatch option for the trials, e.g. --slurm-arg=--mem=8G "
                  "(repeatable)");
  cmd->add_option("--image", l->image, "k8s: the container image (deploy/Dockerfile)");
  cmd->add_option("--claim", l->claim, "k8s: the shared results PersistentVolumeClaim");
}

}  // namespace copo::coordinator
