// Settings profiles (docs/spec.md 2.5): complete, named sets of a trial's learning settings,
// shipped as text-format TrialConfig files in profiles/ (profiles/paper.txtpb: the paper's
// text, copo's defaults; profiles/reference.txtpb: the CoPO repository's scripts, which
// produced the published numbers). `copo train --settings NAME` and a sweep or experiment
// file's `settings: NAME` select one. Precedence, lowest first: the profile, then --config,
// then the flags given on the command line (and a sweep file's own keys), then --set.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "proto/messages.pb.h"

namespace copo::config {

// The profile names, in a fixed order: "paper", "reference".
const std::vector<std::string>& ProfileNames();

// The folder the profile files are read from: $COPO_PROFILES_DIR if set, else
// <executable>/../share/copo/profiles when it exists (an installed copo), else the source
// tree's profiles/ (compiled in), so that the user's working folder does not matter.
std::string ProfilesDir();

// The file of a profile; an unknown name is Invalid, in one line listing the valid names.
StatusOr<std::string> ProfilePath(const std::string& name);

// Merges the named profile into *trial (the fields it sets replace trial's).
Status MergeProfile(const std::string& name, proto::TrialConfig* trial);

// "path=value" for each setting in which the profile differs from the defaults, in field
// order (for `copo sweep --dry-run` and `copo experiment --dry-run`).
StatusOr<std::vector<std::string>> ProfileDifferences(const std::string& name);

}  // namespace copo::config
