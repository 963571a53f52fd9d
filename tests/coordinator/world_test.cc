// Which world a tested population drives in (copo eval / render / transplant --world,
// --obs-encoding, --vehicle): the CoPO authors' files get pgdrive's multi-agent envs of mid
// 2021, a checkpoint its trial's settings, and the flags override either.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "coordinator/commands.h"

namespace copo::coordinator {
namespace {

const std::string kAuthorsFile = COPO_TEST_DATA_DIR "/published/ippo_inter.npz";

struct Parts {
  bool encoding_2021, vehicle_2021, toll_shared;
  bool operator==(const Parts&) const = default;
};

Parts Of(const PopulationSource& src) {
  auto w = PopulationWorld(src);
  EXPECT_TRUE(w.ok()) << w.status().message();
  if (!w.ok()) return {};
  return {w->pgdrive_2021_state_encoding(), w->pgdrive_2021_vehicle(),
          w->toll_flag_shared_counter()};
}

TEST(PopulationWorld, AuthorsFilesLearnedInPgdrive2021) {
  PopulationSource src;
  src.policy_npz = kAuthorsFile;
  EXPECT_EQ(Of(src), (Parts{true, true, false}));  // its encoding, vehicle, own toll counters
  src.world = "metadrive";
  EXPECT_EQ(Of(src), (Parts{false, false, true}));
  src.vehicle = "pgdrive2021";  // a part over the world
  EXPECT_EQ(Of(src), (Parts{false, true, true}));
  src.world = "auto";
  src.vehicle = "auto";
  src.obs_encoding = "metadrive";
  EXPECT_EQ(Of(src), (Parts{false, true, false}));
}

TEST(PopulationWorld, BuiltInPoliciesDriveMetaDrive) {
  PopulationSource src;
  src.policy = "heuristic";
  EXPECT_EQ(Of(src), (Parts{false, false, true}));
  src.world = "pgdrive2021";
  EXPECT_EQ(Of(src), (Parts{true, true, false}));
}

TEST(PopulationWorld, ACheckpointKeepsItsTrialsWorld) {
  const auto dir = std::filesystem::temp_directory_path() / "copo_world_test";
  std::filesystem::create_directories(dir / "checkpoints");
  std::ofstream(dir / "params.txtpb")
      << "env { pgdrive_2021_vehicle: true toll_flag_shared_counter: false }\n";
  PopulationSource src;
  src.checkpoint = (dir / "checkpoints").string();
  EXPECT_EQ(Of(src), (Parts{false, true, false}));
  src.world = "metadrive";
  EXPECT_EQ(Of(src), (Parts{false, false, true}));
  std::filesystem::remove_all(dir);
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
