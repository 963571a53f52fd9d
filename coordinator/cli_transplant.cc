// `copo export` and `copo transplant`: their options (coordinator/transplant.h runs them).
#include <memory>

#include "coordinator/cli.h"
#include "coordinator/transplant.h"

namespace copo::coordinator {

Command AddExportCommand(CLI::App& app) {
  struct Parsed {
    std::string checkpoint, npz;
  };
  auto p = std::make_shared<Parsed>();
  CLI::App* cmd = app.add_subcommand(
      "export", "a trained policy as .npz in the CoPO authors' TensorFlow layout");
  cmd->add_option("--checkpoint", p->checkpoint, "a results folder or checkpoint file")->required();
  cmd->add_option("--npz", p->npz, "output file (.npz)")->required();
  return {cmd, [p] { return RunExport(p->checkpoint, p->npz); }};
}

Command AddTransplantCommand(CLI::App& app) {
  auto opt = std::make_shared<TransplantOptions>();
  CLI::App* cmd = app.add_subcommand(
      "transplant",
      "every .npz population in a folder drives its scenario; a table beside MetaDrive's figures");
  cmd->add_option("dir", opt->dir, "folder of .npz policies")->required();
  cmd->add_option("--out", opt->out, "also write the Markdown table here");
  cmd->add_option("--episodes", opt->episodes, "test episodes per population")
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--seed", opt->seed, "seed of the first episode")->check(IntegerIn(0, kMaxSeed));
  cmd->add_option("--world", opt->world,
                  "the world, as for eval (auto: each file's markers, else pgdrive2021)")
      ->check(CLI::IsMember(WorldVersionNames()));
  cmd->add_option("--obs-encoding", opt->obs_encoding, "only the ego-state encoding, as for eval")
      ->check(CLI::IsMember(WorldVersionNames()));
  cmd->add_option("--vehicle", opt->vehicle, "only the vehicle, as for eval")
      ->check(CLI::IsMember(WorldVersionNames()));
  cmd->add_option("--rules", opt->rules, "only the rules, as for eval")
      ->check(CLI::IsMember(WorldVersionNames()));
  cmd->add_option("--line-cut", opt->line_cut, "only the lane-line boxes, as for eval")
      ->check(CLI::IsMember(WorldVersionNames()));
  cmd->add_option("--env-set", opt->env_set,
                  "FIELD=VALUE: an env setting over the world, as for eval");
  cmd->add_option("--lidar-mask", opt->lidar_mask, "only the lidar, as for eval")
      ->check(CLI::IsMember(LidarMaskNames()));
  cmd->add_option("--parking-spaces", opt->parking_spaces,
                  "only the Parking Lot's spaces, as for eval")
      ->check(CLI::IsMember(ParkingSpacesNames()));
  return {cmd, [opt] { return RunTransplant(*opt); }};
}

}  // namespace copo::coordinator
