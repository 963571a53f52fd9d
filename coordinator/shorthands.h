// The shorthands for a trial's settings, in one table: each is a `copo train` flag
// (`--steps 2048`), a key of a sweep or experiment profile (`steps: 2048`; three of them
// also as the grid's lists: `scenarios`, `algorithms`, `seeds`) and, where it makes sense,
// a `copo bench train` flag. A shorthand only stands for settings of the trial
// (docs/settings.md): their defaults and ranges are the schema's, never restated here.
#pragma once

#include <string>
#include <vector>

#include "common/status.h"
#include "proto/messages.pb.h"

namespace copo::coordinator {

struct Shorthand {
  std::string flag;                // "--batch-steps"
  std::string help;                // for --help; the default is added from the schema
  std::vector<std::string> paths;  // the settings it sets, each to its value
  // 0 sets nothing (the scenario's own values stay): --episode-steps.
  bool zero_sets_nothing = false;
  std::string sweep_list;  // the sweep's list of its values ("seeds"), or none
  std::string value_name;  // for --help: NAME for a text setting, N for a number
  // A name from a registry (the scenarios, the algorithms): its valid values and what they
  // are called in errors; none for a number.
  std::vector<std::string> (*names)() = nullptr;
  std::string names_what;

  // "batch_steps": the key of a sweep or experiment profile.
  std::string SweepKey() const;
};

// Every shorthand, in the order --help lists them.
const std::vector<Shorthand>& Shorthands();
// The shorthand with this flag ("--steps") or sweep key ("steps"), or nullptr.
const Shorthand* FindShorthand(const std::string& flag_or_key);

// The settings `flag value` stands for ("total_env_steps=2048"), each checked: a value its
// setting cannot hold, that lies outside the setting's range or that its registry does not
// name is an error that begins with `as` (the flag, or the sweep's key) and the value.
StatusOr<std::vector<std::string>> ShorthandSets(const Shorthand& s, const std::string& value,
                                                 const std::string& as);
// Applies the shorthands given, in order, to *trial.
Status ApplyShorthands(const std::vector<std::pair<std::string, std::string>>& given,
                       proto::TrialConfig* trial);

}  // namespace copo::coordinator
