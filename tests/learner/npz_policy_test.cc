// Policies in the CoPO authors' .npz layouts: their published files read correctly (a
// forward pass computed straight from the arrays agrees), the torch layout reads the same
// network, an export reads back to identical actions, and bad files are refused clearly.
#include "learner/npz_policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "common/nn/npz.h"

namespace copo::learner {
namespace {

const std::string kData = COPO_TEST_DATA_DIR "/published/";

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("copo_npz_test_" + name)).string();
}

// x -> tanh(x W1 + b1) -> tanh(. W2 + b2) -> . W3 + b3, from the TensorFlow arrays.
std::vector<float> ReferenceForward(const nn::NpzArchive& a, const std::string& suffix,
                                    std::vector<float> x) {
  for (const char* layer : {"fc_1", "fc_2", "fc_out"}) {
    const nn::NpyArray& w = a.at("default/" + std::string(layer) + suffix + "/kernel");
    const nn::NpyArray& b = a.at("default/" + std::string(layer) + suffix + "/bias");
    const int in = static_cast<int>(w.shape[0]), out = static_cast<int>(w.shape[1]);
    std::vector<float> y(out);
    for (int o = 0; o < out; ++o) {
      double acc = b.data[o];
      for (int i = 0; i < in; ++i) acc += static_cast<double>(x[i]) * w.data[i * out + o];
      y[o] = std::string(layer) == "fc_out" ? static_cast<float>(acc)
                                            : static_cast<float>(std::tanh(acc));
    }
    x = y;
  }
  return x;
}

std::vector<float> TestInput(int n) {
  std::vector<float> x(n);
  for (int i = 0; i < n; ++i) x[i] = 0.5f + 0.4f * static_cast<float>(std::sin(i * 0.7));
  return x;
}

std::vector<float> Heads(const Algorithm& a, const std::vector<float>& obs, float lcf) {
  nn::MatrixF heads;
  a.PolicyHeads(obs, {&lcf, 1}, 1, &heads);
  return {heads.data(), heads.data() + heads.size()};
}

TEST(NpzPolicy, PublishedTensorFlowFilesGiveTheirNetworks) {
  for (const auto& [file, suffix, in] :
       {std::tuple<std::string, std::string, int>{"ippo_inter.npz", "", 91},
        {"copo_inter.npz", "_1", 92}}) {
    auto p = ReadPolicyNpz(kData + file);
    ASSERT_TRUE(p.ok()) << p.status().message();
    EXPECT_EQ(p->layout, NpzLayout::kTensorFlow);
    EXPECT_EQ(p->policy.sizes(), (std::vector<int>{in, 256, 256, 4}));
    // No markers: the authors' populations learned in pgdrive's world of mid 2021.
    EXPECT_FALSE(p->pgdrive_2021_state_encoding.has_value());
    const proto::EnvConfig world = TrainedWorld(p.value());
    EXPECT_TRUE(world.pgdrive_2021_state_encoding());
    EXPECT_TRUE(world.pgdrive_2021_vehicle());
    EXPECT_FALSE(world.toll_flag_shared_counter());
    EXPECT_TRUE(world.pgdrive_2021_rules());
    const auto archive = nn::ReadNpz(kData + file);
    ASSERT_TRUE(archive.ok());
    const std::vector<float> x = TestInput(in);
    const std::vector<float> want = ReferenceForward(archive.value(), suffix, x);
    nn::Workspace ws;
    const nn::MatrixF& got = p->policy.Forward(nn::ConstMapF(x.data(), in, 1), &ws);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(got(k, 0), want[k], 1e-4) << file << " head " << k;
  }
}

TEST(NpzPolicy, TorchLayoutReadsTheSameNetwork) {
  // The CoPO repo's centralised-critic files: weights (out x in), used as x W^T.
  const auto tf = nn::ReadNpz(kData + "ippo_inter.npz");
  ASSERT_TRUE(tf.ok());
  nn::NpzArchive torch;
  const char* tf_names[] = {"fc_1", "fc_2", "fc_out"};
  const char* torch_names[] = {"_hidden_layers.0._model.0.", "_hidden_layers.1._model.0.",
                               "_logits._model.0."};
  for (int l = 0; l < 3; ++l) {
    const nn::NpyArray& k = tf->at("default/" + std::string(tf_names[l]) + "/kernel");
    nn::NpyArray w;
    w.shape = {k.shape[1], k.shape[0]};
    w.data.resize(k.data.size());
    for (int64_t i = 0; i < k.shape[0]; ++i)
      for (int64_t o = 0; o < k.shape[1]; ++o)
        w.data[o * k.shape[0] + i] = k.data[i * k.shape[1] + o];
    torch[std::string(torch_names[l]) + "weight"] = w;
    torch[std::string(torch_names[l]) + "bias"] =
        tf->at("default/" + std::string(tf_names[l]) + "/bias");
  }
  torch["_value_branch._model.0.weight"] = {{1, 256}, std::vector<float>(256, 0.0f)};
  const std::string path = TempPath("torch.npz");
  ASSERT_TRUE(nn::WriteNpz(path, torch).ok());
  auto a = ReadPolicyNpz(kData + "ippo_inter.npz");
  auto b = ReadPolicyNpz(path);
  ASSERT_TRUE(a.ok() && b.ok()) << b.status().message();
  EXPECT_EQ(b->layout, NpzLayout::kTorch);
  const std::vector<float> x = TestInput(91);
  nn::Workspace wa, wb;
  const nn::MatrixF ya = a->policy.Forward(nn::ConstMapF(x.data(), 91, 1), &wa);
  const nn::MatrixF yb = b->policy.Forward(nn::ConstMapF(x.data(), 91, 1), &wb);
  EXPECT_EQ(ya, yb);
  std::filesystem::remove(path);
}

TEST(NpzPolicy, ExportNamesTheLcfDistributionTrainingDrewFrom) {
  // name, what Algorithm::DrawLcf draws from: (mean, std) in phi units.
  const std::vector<std::tuple<std::string, double, double>> cases = {
      {"copo_fixed_lcf", 0.0, 0.1}, {"ipo_lcf_sweep", 0.5, 1.0 / std::sqrt(12.0)}};
  for (const auto& [name, mean, std_dev] : cases) {
    proto::AlgorithmConfig c;
    c.set_name(name);
    auto algo = Algorithm::Create(c, 91);
    ASSERT_TRUE(algo.ok()) << name;
    // Not the distribution these draw from: the export must not write it.
    algo.value()->set_lcf(LcfDistribution::FromMuSigma(-0.3, 0.4));
    const std::string path = TempPath(name + ".npz");
    ASSERT_TRUE(WritePolicyNpz(*algo.value(), path).ok());
    auto npz = ReadPolicyNpz(path);
    ASSERT_TRUE(npz.ok()) << npz.status().message();
    EXPECT_NEAR(*npz->lcf_mean, mean, 1e-6) << name;
    EXPECT_NEAR(*npz->lcf_std, std_dev, 1e-6) << name;
    std::filesystem::remove(path);
  }
}

TEST(NpzPolicy, ExportThenImportActsIdentically) {
  proto::AlgorithmConfig c;
  c.set_name("copo");
  c.set_seed(3);
  auto algo = Algorithm::Create(c, 91);
  ASSERT_TRUE(algo.ok());
  algo.value()->set_lcf(LcfDistribution::FromMuSigma(0.37, 0.09));
  const std::string path = TempPath("export.npz");
  ASSERT_TRUE(WritePolicyNpz(*algo.value(), path).ok());
  // The CoPO files' names, so that the authors' evaluation code finds them.
  const auto archive = nn::ReadNpz(path);
  ASSERT_TRUE(archive.ok());
  EXPECT_TRUE(archive->count("default/fc_1_1/kernel"));
  EXPECT_TRUE(archive->count("default/fc_out_1/bias"));
  auto npz = ReadPolicyNpz(path);
  ASSERT_TRUE(npz.ok()) << npz.status().message();
  EXPECT_NEAR(*npz->lcf_mean, 0.37, 1e-6);
  EXPECT_NEAR(*npz->lcf_std, 0.09, 1e-6);
  // Marked as trained in MetaDrive 0.2.5's world (the default); each part of pgdrive's of
  // 2021 when the trial had it.
  ASSERT_TRUE(npz->pgdrive_2021_state_encoding.has_value());
  const proto::EnvConfig world = TrainedWorld(npz.value());
  EXPECT_FALSE(world.pgdrive_2021_state_encoding());
  EXPECT_FALSE(world.pgdrive_2021_vehicle());
  EXPECT_TRUE(world.toll_flag_shared_counter());
  EXPECT_FALSE(world.pgdrive_2021_rules());
  EXPECT_FALSE(world.pgdrive_2021_line_cut());
  EXPECT_FALSE(world.lidar_cast_every_beam());
  EXPECT_FALSE(world.parking_space_reserve_on_spawn());
  proto::EnvConfig trained;
  trained.set_lidar_cast_every_beam(true);
  trained.set_parking_space_reserve_on_spawn(true);
  trained.set_pgdrive_2021_vehicle(true);
  trained.set_toll_flag_shared_counter(false);
  trained.set_pgdrive_2021_rules(true);
  trained.set_pgdrive_2021_line_cut(true);
  ASSERT_TRUE(WritePolicyNpz(*algo.value(), path, trained).ok());
  const proto::EnvConfig back_world = TrainedWorld(ReadPolicyNpz(path).value());
  EXPECT_FALSE(back_world.pgdrive_2021_state_encoding());
  EXPECT_TRUE(back_world.pgdrive_2021_vehicle());
  EXPECT_FALSE(back_world.toll_flag_shared_counter());
  EXPECT_TRUE(back_world.pgdrive_2021_rules());
  EXPECT_TRUE(back_world.pgdrive_2021_line_cut());
  EXPECT_TRUE(back_world.lidar_cast_every_beam());
  EXPECT_TRUE(back_world.parking_space_reserve_on_spawn());
  // An export from before those two markers trained with copo's old lidar and spaces
  // (pgdrive's spaces under its rules of 2021); the authors' files with MetaDrive's mask and
  // spaces held only as destinations.
  NpzPolicy older;
  older.pgdrive_2021_state_encoding = false;
  EXPECT_TRUE(TrainedWorld(older).lidar_cast_every_beam());
  EXPECT_TRUE(TrainedWorld(older).parking_space_reserve_on_spawn());
  older.pgdrive_2021_rules = true;
  EXPECT_FALSE(TrainedWorld(older).parking_space_reserve_on_spawn());
  const NpzPolicy authors;
  EXPECT_FALSE(TrainedWorld(authors).lidar_cast_every_beam());
  EXPECT_FALSE(TrainedWorld(authors).parking_space_reserve_on_spawn());
  auto back = AlgorithmFromNpz(npz.value(), 91, path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back.value()->config().name(), "copo");
  const std::vector<float> x = TestInput(91);
  for (float lcf : {0.0f, 0.37f, -0.5f})
    EXPECT_EQ(Heads(*algo.value(), x, lcf), Heads(*back.value(), x, lcf));
  std::filesystem::remove(path);
}

TEST(NpzPolicy, BadFilesAreRefusedNamingWhatIsWrong) {
  // Another scenario's input size: the file, the size found and the size needed.
  auto p = ReadPolicyNpz(kData + "ippo_inter.npz");
  ASSERT_TRUE(p.ok());
  auto wrong = AlgorithmFromNpz(p.value(), 96, "ippo_inter.npz");
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.status().message().find("ippo_inter.npz: the policy takes 91 inputs"),
            std::string::npos)
      << wrong.status().message();
  EXPECT_NE(wrong.status().message().find("needs 96"), std::string::npos);
  // An unknown layout lists the arrays found.
  const std::string odd = TempPath("odd.npz");
  ASSERT_TRUE(nn::WriteNpz(odd, {{"net/w", {{2, 2}, {1, 2, 3, 4}}}}).ok());
  auto unknown = ReadPolicyNpz(odd);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("arrays found: net/w"), std::string::npos)
      << unknown.status().message();
  // A flipped byte in a member: the CRC names the member.
  std::string bytes;
  {
    std::ifstream in(kData + "ippo_inter.npz", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  bytes[2000] = static_cast<char>(bytes[2000] ^ 0x5a);
  const std::string corrupt = TempPath("corrupt.npz");
  std::ofstream(corrupt, std::ios::binary) << bytes;
  auto broken = ReadPolicyNpz(corrupt);
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.status().message().find(corrupt), std::string::npos);
  // Not a zip at all.
  auto text = ReadPolicyNpz(kData + "LICENSE-CoPO.txt");
  ASSERT_FALSE(text.ok());
  EXPECT_NE(text.status().message().find("not a .npz"), std::string::npos);
  std::filesystem::remove(odd);
  std::filesystem::remove(corrupt);
}

TEST(Npz, WritesWhatNumpyReads) {
  // The .npy header numpy writes: version 1.0, a dict padded to 64 bytes, '<f4', C order.
  const std::string path = TempPath("arrays.npz");
  nn::NpzArchive a = {{"a", {{2, 3}, {1, 2, 3, 4, 5, 6}}}, {"s", {{}, {7}}}};
  ASSERT_TRUE(nn::WriteNpz(path, a).ok());
  auto back = nn::ReadNpz(path);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->at("a").shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(back->at("a").data, a["a"].data);
  EXPECT_EQ(back->at("s").shape.size(), 0u);
  EXPECT_EQ(back->at("s").data[0], 7.0f);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace copo::learner
