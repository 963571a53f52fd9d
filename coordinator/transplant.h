// `copo transplant DIR`: the fidelity table. Every .npz policy in a folder (the CoPO
// authors' populations trained in MetaDrive 0.2.5, or our exports) drives its scenario
// here; the table puts our success, crash and out-of-road rates next to the figures the
// same populations reach in MetaDrive. `copo export`: a results folder's policy as .npz.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"

namespace copo::coordinator {

struct TransplantOptions {
  std::string dir;    // folder of .npz files
  std::string out;    // Markdown table (default: print only)
  int episodes = 20;  // stochastic test episodes per population
  uint64_t seed = 0;
  std::string obs_encoding = "auto";  // as copo eval's --obs-encoding
  std::string vehicle = "auto";       // as copo eval's --vehicle
  std::string rules = "auto";         // as copo eval's --rules
  std::string line_cut = "auto";      // as copo eval's --line-cut
  std::string world = "auto";         // as copo eval's --world
  std::vector<std::string> env_set;   // as copo eval's --env-set
};
Status RunTransplant(const TransplantOptions& opt);

// Writes the latest checkpoint of `checkpoint` (a results folder or a checkpoint file)
// as a TensorFlow-layout .npz (learner/npz_policy.h).
Status RunExport(const std::string& checkpoint, const std::string& npz);

// The scenario a CoPO-repo file name refers to ("copo_inter.npz" -> "intersection"), or
// empty when the name says nothing.
std::string ScenarioOfPolicyFile(const std::string& file_name);

}  // namespace copo::coordinator
