// The published success rates: the binary carries data/published_success.csv as it is in
// the source tree, every paper and benchmark figure is there, and a damaged file is refused
// naming its line.
#include "evaluation/published_success.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>
#include <utility>

namespace copo::evaluation {
namespace {

const char kHeader[] =
    "algorithm,variant,scenario,paper_mean,paper_std,benchmark_mean,benchmark_std,"
    "benchmark_2022_07_mean,benchmark_2022_07_std,npz,authors_checkpoint,source\n";

TEST(PublishedSuccess, TheBinaryCarriesTheSourceTreesFile) {
  std::ifstream in(COPO_SOURCE_DIR "/data/published_success.csv");
  ASSERT_TRUE(in) << "no data/published_success.csv";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(std::string(PublishedSuccessCsv()), text.str());
}

TEST(PublishedSuccess, EveryPaperAndBenchmarkFigureIsThere) {
  const auto& rows = PublishedSuccessRows();
  ASSERT_TRUE(rows.ok()) << rows.status().message();
  std::set<std::string> paper, benchmark, july;
  for (const PublishedSuccess& r : rows.value()) {
    if (!r.paper_mean.empty()) paper.insert(r.algorithm + "/" + r.scenario);
    if (!r.benchmark_mean.empty())
      benchmark.insert(r.algorithm + "/" + r.variant + "/" + r.scenario);
    if (!r.benchmark_2022_07_mean.empty())
      july.insert(r.algorithm + "/" + r.variant + "/" + r.scenario);
  }
  EXPECT_EQ(paper.size(), 20u);      // Table 1: IPO, MFPO, CL, CoPO in five scenarios
  EXPECT_EQ(benchmark.size(), 25u);  // IPPO, CCPPO (two critics), CL, CoPO in the same five
  EXPECT_EQ(july.size(), 20u);       // the first round without CL
  for (const PublishedSuccess& r : rows.value())
    if (r.npz == "ippo_tollgate.npz") {
      EXPECT_EQ(r.paper_mean, "82.90");
      EXPECT_EQ(r.benchmark_mean, "4.41");
      EXPECT_EQ(r.benchmark_2022_07_mean, "74.72");
    }
}

TEST(PublishedSuccess, ADamagedFileIsRefusedNamingItsLine) {
  auto refused = [](const std::string& csv) {
    auto rows = ParsePublishedSuccess(csv);
    return rows.ok() ? std::string("accepted") : rows.status().message();
  };
  const std::string good =
      "ipo,,roundabout,70.81,1.95,66.43,4.99,64.55,5.17,ippo_round.npz,,"
      "paper+benchmark+benchmark_2022_07\n";
  EXPECT_TRUE(ParsePublishedSuccess(std::string("# a comment\n") + kHeader + good).ok());
  const std::string header = kHeader;
  // Each damaged file and the words its refusal must hold.
  const std::pair<std::string, std::string> damaged[] = {
      {good, "line 1: the header is not algorithm, variant"},
      {header + "ipo,,roundabout,70.81,1.95\n", "line 2: 5 fields, not 12"},
      {header + "ipo,,roundabout,70.81,,,,,,,,paper\n", "line 2: a mean without its std"},
      {header + "ipo,,roundabout,,,,,64.55,,,,benchmark_2022_07\n",
       "line 2: a mean without its std"},
      {header + "ipo,,roundabout,70,81,1.95,,,,,,,paper\n", "line 2: 13 fields, not 12"},
      {header + "ipo,,roundabout,7O.81,1.95,,,,,,,paper\n", "'7O.81' / '1.95' is not a number"},
      {header + "ipo,,roundabot,70.81,1.95,,,,,,,paper\n",
       "unknown scenario 'roundabot' (did you mean 'roundabout'?)"},
      {header + good + good, "line 3: a second row of ipo"}};
  for (const auto& [csv, why] : damaged)
    EXPECT_NE(refused(csv).find(why), std::string::npos) << why << ": " << refused(csv);
  EXPECT_EQ(refused(""), "published_success.csv: no header line");
}

}  // namespace
}  // namespace copo::evaluation
