// Which world a tested population drives in (copo eval / render / transplant --world,
// --obs-encoding, --vehicle, --rules): the CoPO authors' files get pgdrive's multi-agent envs of
// mid 2021, a checkpoint its trial's settings, and the flags override either.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "coordinator/commands.h"

namespace copo::coordinator {
namespace {

const std::string kAuthorsFile = COPO_TEST_DATA_DIR "/published/ippo_inter.npz";

struct Parts {
  bool encoding_2021, vehicle_2021, toll_shared, rules_2021;
  bool operator==(const Parts&) const = default;
};

Parts Of(const PopulationSource& src) {
  auto w = PopulationWorld(src);
  EXPECT_TRUE(w.ok()) << w.status().message();
  if (!w.ok()) return {};
  return {w->pgdrive_2021_state_encoding(), w->pgdrive_2021_vehicle(),
          w->toll_flag_shared_counter(), w->pgdrive_2021_rules()};
}

TEST(PopulationWorld, AuthorsFilesLearnedInPgdrive2021) {
  PopulationSource src;
  src.policy_npz = kAuthorsFile;
  // Its encoding, vehicle, own toll counters and rules.
  EXPECT_EQ(Of(src), (Parts{true, true, false, true}));
  src.world = "metadrive";
  EXPECT_EQ(Of(src), (Parts{false, false, true, false}));
  src.vehicle = "pgdrive2021";  // a part over the world
  EXPECT_EQ(Of(src), (Parts{false, true, true, false}));
  src.world = "auto";
  src.vehicle = "auto";
  src.obs_encoding = "metadrive";
  EXPECT_EQ(Of(src), (Parts{false, true, false, true}));
  src.obs_encoding = "auto";
  src.rules = "metadrive";
  EXPECT_EQ(Of(src), (Parts{true, true, false, false}));
}

TEST(PopulationWorld, BuiltInPoliciesDriveMetaDrive) {
  PopulationSource src;
  src.policy = "heuristic";
  EXPECT_EQ(Of(src), (Parts{false, false, true, false}));
  src.world = "pgdrive2021";
  EXPECT_EQ(Of(src), (Parts{true, true, false, true}));
}

TEST(PopulationWorld, ACheckpointKeepsItsTrialsWorld) {
  const auto dir = std::filesystem::temp_directory_path() / "copo_world_test";
  std::filesystem::create_directories(dir / "checkpoints");
  std::ofstream(dir / "params.txtpb")
      << "env { pgdrive_2021_vehicle: true toll_flag_shared_counter: false "
         "pgdrive_2021_rules: true }\n";
  PopulationSource src;
  src.checkpoint = (dir / "checkpoints").string();
  EXPECT_EQ(Of(src), (Parts{false, true, false, true}));
  src.world = "metadrive";
  EXPECT_EQ(Of(src), (Parts{false, false, true, false}));
  std::filesystem::remove_all(dir);
}

TEST(PopulationWorld, TheLineCutOfBefore2021July29IsAskedFor) {
  // Neither world cuts lines as pgdrive did until 2021-07-29 unless asked; a checkpoint
  // keeps its trial's cut.
  PopulationSource src;
  src.policy_npz = kAuthorsFile;
  auto cut = [&] {
    auto w = PopulationWorld(src);
    EXPECT_TRUE(w.ok()) << w.status().message();
    return w.ok() && w->pgdrive_2021_line_cut();
  };
  EXPECT_FALSE(cut());
  src.line_cut = "pgdrive2021";
  EXPECT_TRUE(cut());
  EXPECT_EQ(Of(src), (Parts{true, true, false, true}));  // nothing else moves
  const auto dir = std::filesystem::temp_directory_path() / "copo_world_cut_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "params.txtpb") << "env { pgdrive_2021_line_cut: true }\n";
  src = PopulationSource();
  src.checkpoint = dir.string();
  EXPECT_TRUE(cut());
  src.line_cut = "metadrive";
  EXPECT_FALSE(cut());
  std::filesystem::remove_all(dir);
  src.line_cut = "2021";
  EXPECT_FALSE(PopulationWorld(src).ok());
}

TEST(PopulationWorld, LidarMaskAndParkingSpaces) {
  // Both worlds have MetaDrive's detector mask and hold spaces only as destinations; a trial
  // stored before the two settings existed ran with copo's old lidar and spaces (its rules
  // of 2021 with pgdrive's spaces); the flags override either.
  auto get = [](const PopulationSource& src) {
    auto w = PopulationWorld(src);
    EXPECT_TRUE(w.ok()) << w.status().message();
    return w.ok() ? std::pair{w->lidar_cast_every_beam(), w->parking_space_reserve_on_spawn()}
                  : std::pair{false, false};
  };
  PopulationSource src;
  src.policy_npz = kAuthorsFile;
  EXPECT_EQ(get(src), (std::pair{false, false}));
  src.world = "metadrive";
  EXPECT_EQ(get(src), (std::pair{false, false}));
  src.lidar_mask = "every-beam";
  src.parking_spaces = "copo";
  EXPECT_EQ(get(src), (std::pair{true, true}));
  const auto dir = std::filesystem::temp_directory_path() / "copo_world_mask_test";
  std::filesystem::create_directories(dir);
  src = PopulationSource();
  src.checkpoint = dir.string();
  std::ofstream(dir / "params.txtpb") << "env { scenario: \"parkinglot\" }\n";
  EXPECT_EQ(get(src), (std::pair{true, true}));
  std::ofstream(dir / "params.txtpb") << "env { pgdrive_2021_rules: true }\n";
  EXPECT_EQ(get(src), (std::pair{true, false}));
  std::ofstream(dir / "params.txtpb")
      << "env { lidar_cast_every_beam: false parking_space_reserve_on_spawn: false }\n";
  EXPECT_EQ(get(src), (std::pair{false, false}));
  src.lidar_mask = "metadrive";
  src.parking_spaces = "metadrive";
  EXPECT_EQ(get(src), (std::pair{false, false}));
  std::filesystem::remove_all(dir);
  src.lidar_mask = "off";
  EXPECT_FALSE(PopulationWorld(src).ok());
  src.lidar_mask = "auto";
  src.parking_spaces = "pgdrive2021";
  EXPECT_FALSE(PopulationWorld(src).ok());
}

TEST(PopulationWorld, UnknownNamesAreRefused) {
  PopulationSource src;
  src.policy = "heuristic";
  src.world = "pgdrive";
  auto w = PopulationWorld(src);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.status().message(), "unknown --world 'pgdrive'; valid: auto, metadrive, pgdrive2021");
}

}  // namespace
}  // namespace copo::coordinator
