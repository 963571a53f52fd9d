// Golden hashes of whole updates, under OpenBLAS's Prescott kernel (CTest pins it; it runs on
// any x86-64). The IPO, MFPO and CoPO-without-meta-update goldens were made by the learner
// before the LCF step was rewritten on per-sample signals (commit 61a19a0), so they show
// that the unchanged paths still give the same bits; the CoPO golden with the meta update
// (equal to the old learner's too on this small case) makes any later change to it a visible,
// deliberate test update.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "common/hash.h"
#include "common/nn/blas_bench.h"
#include "learner/algorithm.h"
#include "learner/synthetic_batch.h"

namespace copo::learner {
namespace {

uint64_t HashAfterTwoUpdates(const std::string& name, bool meta_update, int threads) {
  proto::AlgorithmConfig c;
  c.set_name(name);
  c.set_seed(3);
  c.set_threads(threads);
  c.set_lcf_meta_update(meta_update);
  auto created = Algorithm::Create(c, 91, CriticExtraDim(c, 91));
  EXPECT_TRUE(created.ok());
  if (!created.ok()) return 0;
  Algorithm& a = *created.value();
  SyntheticBatchSpec spec;
  spec.length = 200;
  spec.fragments = 6;
  const TrainBatch batch = MakeSyntheticBatch(a, spec, 5);
  for (int i = 0; i < 2; ++i) EXPECT_TRUE(a.Update(batch).ok());
  Fnv1a h;
  auto add = [&](std::span<const float> p) { h.Bytes(p.data(), p.size() * sizeof(float)); };
  add(a.policy().params());
  for (int k = 0; k < 3; ++k)
    if (a.critic(k)) add(a.critic(k)->params());
  h.Add(a.lcf().p);
  h.Add(a.lcf().q);
  return h.digest();
}

TEST(UpdateGolden, WholeUpdatesGiveTheirGoldenBits) {
  if (nn::BlasCoreName() != "Prescott")
    GTEST_SKIP() << "the goldens are for OpenBLAS's Prescott kernel, this is "
                 << nn::BlasCoreName();
  nn::SetBlasThreads(1);
  struct Golden {
    const char* name;
    bool meta_update;
    uint64_t hash;
  };
  const Golden goldens[] = {
      {"ipo", false, 0x0ce4d83c9e7e971cULL},
      {"mfpo", false, 0xaa7fe78c72b59cdaULL},
      {"copo", false, 0xc704884b610c500aULL},
      {"copo", true, 0x4ef044fb8cffd7cfULL},
  };
  for (const Golden& g : goldens) {
    for (int threads : {1, 2}) {
      const uint64_t got = HashAfterTwoUpdates(g.name, g.meta_update, threads);
      std::printf("%s meta %d threads %d: 0x%016llxULL\n", g.name, g.meta_update, threads,
                  static_cast<unsigned long long>(got));
      EXPECT_EQ(got, g.hash) << g.name << (g.meta_update ? " with" : " without")
                             << " the meta update, " << threads << " thread(s)";
    }
  }
}

}  // namespace
}  // namespace copo::learner
