#include "coordinator/shorthands.h"

#include <google/protobuf/text_format.h>

#include <algorithm>

#include "common/config/setting_ranges.h"
#include "common/config/trial_settings.h"
#include "common/strings.h"
#include "learner/algorithm.h"
#include "sim/scenario.h"

namespace copo::coordinator {
namespace {

// The default of a setting, as copo settings prints it ("1000000", "\"roundabout\"").
std::string DefaultOf(const std::string& path) {
  proto::TrialConfig defaults;
  config::SetDefaultsExplicitly(&defaults);
  const google::protobuf::Message* m = &defaults;
  const google::protobuf::FieldDescriptor* f = nullptr;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    f = m->GetDescriptor()->FindFieldByName(path.substr(start, dot - start));
    if (!f || dot == std::string::npos) break;
    m = &m->GetReflection()->GetMessage(*m, f);
    start = dot + 1;
  }
  std::string text;
  if (f) google::protobuf::TextFormat::PrintFieldValueToString(*m, f, -1, &text);
  return text;
}

std::vector<Shorthand> MakeTable() {
  // flag, help, the settings it sets, whether 0 sets nothing, the sweep's list of it.
  auto row = [](std::string flag, std::string help, std::vector<std::string> paths,
                bool zero_sets_nothing = false, std::string sweep_list = "") {
    Shorthand s;
    s.flag = std::move(flag);
    s.help = std::move(help);
    s.paths = std::move(paths);
    s.zero_sets_nothing = zero_sets_nothing;
    s.sweep_list = std::move(sweep_list);
    return s;
  };
  auto named = [](Shorthand s, std::vector<std::string> (*names)(), std::string what) {
    s.names = names;
    s.names_what = std::move(what);
    s.help = s.names_what + ": " + JoinNames(names());
    return s;
  };
  std::vector<Shorthand> t = {
      named(row("--env", "", {"env.scenario"}, false, "scenarios"), sim::ScenarioNames, "scenario"),
      named(row("--algo", "", {"algorithm.name"}, false, "algorithms"), learner::AlgorithmNames,
            "algorithm"),
      row("--seed", "trial seed", {"algorithm.seed"}, false, "seeds"),
      row("--steps", "env steps to train for", {"total_env_steps"}),
      row("--workers", "rollout worker processes", {"workers"}),
      row("--agents", "num_agents (0: the scenario's default)", {"env.num_agents"}),
      row("--batch-steps", "env steps per train batch", {"train_batch_env_steps"}),
      row("--episode-steps",
          "cap episodes at this many env steps: respawning stops there too (0: the scenario's "
          "own values)",
          {"env.max_episode_steps", "env.respawn_until_step"}, true),
      row("--checkpoint-every", "iterations between checkpoints", {"checkpoint_every"}),
      row("--rollout-streams",
          "environment streams that sample each batch, spread over the workers; the trial is "
          "the same for any --workers (more workers than streams idle)",
          {"rollout_streams"}),
      row("--keep-checkpoints", "newest checkpoints kept on disk (0: all)", {"keep_checkpoints"}),
      row("--learner-threads", "threads of the update", {"algorithm.threads"}),
  };
  for (Shorthand& s : t) {
    std::string defaults;
    for (const std::string& p : s.paths)
      defaults += (defaults.empty() ? "" : ", ") + p + " " + DefaultOf(p);
    s.value_name = DefaultOf(s.paths.front()).rfind('"', 0) == 0 ? "NAME" : "N";
    s.help += " (sets " + defaults + ")";
  }
  return t;
}

}  // namespace

std::string Shorthand::SweepKey() const {
  std::string key = flag.substr(2);
  for (char& c : key)
    if (c == '-') c = '_';
  return key;
}

const std::vector<Shorthand>& Shorthands() {
  static const std::vector<Shorthand> table = MakeTable();
  return table;
}

const Shorthand* FindShorthand(const std::string& name) {
  for (const Shorthand& s : Shorthands())
    if (s.flag == name || s.SweepKey() == name) return &s;
  return nullptr;
}

StatusOr<std::vector<std::string>> ShorthandSets(const Shorthand& s, const std::string& value,
                                                 const std::string& as) {
  std::vector<std::string> sets;
  if (s.zero_sets_nothing && value == "0") return sets;
  // Checked alone, over the defaults (all within their ranges), so that the error names
  // the flag or key.
  const std::string where = as + (as.rfind("--", 0) == 0 ? " " : ": ") + value + ": ";
  if (s.names) {
    const std::vector<std::string> names = s.names();
    if (std::find(names.begin(), names.end(), value) == names.end())
      return Status::Invalid(where + UnknownName(s.names_what, value, names));
  }
  proto::TrialConfig probe;
  for (const std::string& p : s.paths) {
    sets.push_back(p + "=" + value);
    if (Status st = config::SetField(&probe, sets.back()); !st.ok())
      return Status::Invalid(where + st.message());
  }
  if (Status st = config::CheckRanges(probe); !st.ok())
    return Status::Invalid(where + st.message());
  return sets;
}

Status ApplyShorthands(const std::vector<std::pair<std::string, std::string>>& given,
                       proto::TrialConfig* trial) {
  for (const auto& [flag, value] : given) {
    const Shorthand* s = FindShorthand(flag);
    if (!s) return Status::Invalid("unknown shorthand " + flag);
    auto sets = ShorthandSets(*s, value, flag);
    if (!sets.ok()) return sets.status();
    for (const std::string& a : sets.value())
      if (Status st = config::SetField(trial, a); !st.ok()) return st;
  }
  return Status::Ok();
}

}  // namespace copo::coordinator
