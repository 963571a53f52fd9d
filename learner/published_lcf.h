// The LCF distributions the CoPO authors tested their published CoPO populations with. Their
// files (best_checkpoints/copo_*.npz, CoPO commit 86975e9) hold the policy network only; the
// authors' evaluation code appends each agent's LCF from a table of their own, keyed by the
// model name (the file name without .npz). These are that table's values for the published
// files, so that copo drives those files as the authors' code does.
#pragma once

#include <optional>
#include <string>

namespace copo::learner {

struct PublishedLcf {
  double mean;  // phi units (angle = phi x 90 deg)
  double std;
};

// The authors' LCF for a published CoPO file, by its file name or path ("copo_inter.npz",
// ".../copo_round.npz"); nullopt for any other name.
std::optional<PublishedLcf> PublishedLcfOf(const std::string& file_name);

}  // namespace copo::learner
