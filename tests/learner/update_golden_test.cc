// Golden hashes of whole updates, per OpenBLAS kernel (CTest runs this test once with each
// kernel pinned: Prescott runs on any x86-64, Haswell needs AVX2). Two sets of settings:
// - "stored": the defaults of before the reference settings became copo's (KL coefficient 1,
//   the per-sample LCF estimator, sigma scaled by pi/2). Their Prescott goldens were made by
//   the learner before the LCF step was rewritten on per-sample signals (commit 61a19a0), so
//   they show that trials stored with those settings still train, and resume, bit for bit.
// - "stored": also the clipped-change value loss for every algorithm (before
//   algorithm.value_loss_clip existed).
// - "defaults": today's defaults (profiles/reference.txtpb), with both LCF estimators. IPO and
//   MFPO's are again the goldens of before 2026-12-24, when for some hours their default was
//   the clamped-square value loss.
// Any change to an update's arithmetic is then a visible, deliberate test update.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "common/hash.h"
#include "common/nn/blas_bench.h"
#include "learner/algorithm.h"
#include "learner/synthetic_batch.h"

namespace copo::learner {
namespace {

struct Case {
  const char* settings;  // "stored" or "defaults"
  const char* name;
  bool meta_update;
  bool per_sample;  // the LCF estimator (CoPO with the meta update only)
};

proto::AlgorithmConfig ConfigOf(const Case& k, int threads) {
  proto::AlgorithmConfig c;
  c.set_name(k.name);
  c.set_seed(3);
  c.set_threads(threads);
  c.set_lcf_meta_update(k.meta_update);
  c.set_lcf_per_sample(k.per_sample);
  if (std::string(k.settings) == "stored") {
    c.set_kl_coeff_initial(1.0f);
    c.set_lcf_sigma_scaled(true);
    c.set_value_loss_clip(proto::AlgorithmConfig::CLIPPED_CHANGE);
  }
  return c;
}

uint64_t HashAfterTwoUpdates(const proto::AlgorithmConfig& c) {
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

struct Golden {
  Case k;
  uint64_t prescott, haswell;
};

const Golden kGoldens[] = {
    {{"stored", "ipo", false, true}, 0x0ce4d83c9e7e971cULL, 0xb7d18d90c1edab33ULL},
    {{"stored", "mfpo", false, true}, 0xaa7fe78c72b59cdaULL, 0x3d58d33f8a1384c0ULL},
    {{"stored", "copo", false, true}, 0xc704884b610c500aULL, 0xb2ae1247f512cabbULL},
    {{"stored", "copo", true, true}, 0x4ef044fb8cffd7cfULL, 0xd8f7d42874680deaULL},
    {{"defaults", "ipo", false, false}, 0xe619a7b2e7399792ULL, 0x9eec14ba6726ea34ULL},
    {{"defaults", "mfpo", false, false}, 0x2c18d1501fd10de3ULL, 0x5e0d268cba1086b7ULL},
    {{"defaults", "copo", false, false}, 0xb05d4d6e107fc953ULL, 0xbb206bb3577be320ULL},
    {{"defaults", "copo", true, false}, 0x615d8535fbd18d17ULL, 0x41c35643ac03c7c8ULL},
    {{"defaults", "copo", true, true}, 0x45dc080aa624349aULL, 0x7c196fdec7897f2dULL},
};

TEST(UpdateGolden, WholeUpdatesGiveTheirGoldenBits) {
  const char* pinned = std::getenv("OPENBLAS_CORETYPE");
  const std::string kernel = pinned ? pinned : "";
  if (kernel != "Prescott" && kernel != "Haswell")
    GTEST_SKIP() << "run under CTest, which pins OPENBLAS_CORETYPE to Prescott or Haswell";
  if (kernel == "Haswell" && !__builtin_cpu_supports("avx2"))
    GTEST_SKIP() << "no AVX2 here: the Haswell goldens are not compared";
  ASSERT_EQ(nn::BlasCoreName(), kernel) << "OpenBLAS did not take the pinned kernel";
  nn::SetBlasThreads(1);
  for (const Golden& g : kGoldens) {
    const uint64_t want = kernel == "Prescott" ? g.prescott : g.haswell;
    for (int threads : {1, 2}) {
      const uint64_t got = HashAfterTwoUpdates(ConfigOf(g.k, threads));
      std::printf("%s %s meta %d per_sample %d threads %d: 0x%016llxULL\n", g.k.settings, g.k.name,
                  g.k.meta_update, g.k.per_sample, threads, static_cast<unsigned long long>(got));
      EXPECT_EQ(got, want) << kernel << ": " << g.k.settings << " " << g.k.name
                           << (g.k.meta_update ? " with" : " without") << " the meta update, "
                           << (g.k.per_sample ? "per-sample" : "means") << " estimator, " << threads
                           << " thread(s)";
    }
  }
}

}  // namespace
}  // namespace copo::learner
