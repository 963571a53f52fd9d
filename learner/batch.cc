#include "learner/batch.h"

#include <cmath>
#include <string>

namespace copo::learner {
namespace {

template <typename T>
bool AllFinite(const std::vector<T>& v, size_t* where) {
  for (size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(static_cast<double>(v[i]))) {
      *where = i;
      return false;
    }
  return true;
}

}  // namespace

Status TrainBatch::Validate() const {
  const size_t n = static_cast<size_t>(size());
  auto shape = [&](const char* name, size_t got, size_t want) -> Status {
    if (got == want) return Status::Ok();
    return Status::Invalid(std::string("batch field ") + name + " has " + std::to_string(got) +
                           " values, expected " + std::to_string(want));
  };
  if (obs_dim <= 0 || act_dim <= 0 || extra_dim < 0) return Status::Invalid("batch dims not set");
  for (const Status& s :
       {shape("obs", obs.size(), n * obs_dim), shape("actions", actions.size(), n * act_dim),
        shape("behaviour_logp", behaviour_logp.size(), n),
        shape("behaviour_dist", behaviour_dist.size(), n * 2 * act_dim),
        shape("reward_neighbour", reward_neighbour.size(), n),
        shape("reward_global", reward_global.size(), n), shape("terminated", terminated.size(), n),
        shape("truncated", truncated.size(), n), shape("lcf", lcf.size(), n),
        shape("critic_extra", critic_extra.size(), n * extra_dim)})
    if (!s.ok()) return s;
  if (fragment_begin.empty() || fragment_begin.front() != 0 ||
      fragment_begin.back() != static_cast<int>(n))
    return Status::Invalid("batch fragments do not cover the transitions");
  for (size_t f = 0; f + 1 < fragment_begin.size(); ++f)
    if (fragment_begin[f + 1] <= fragment_begin[f]) return Status::Invalid("empty batch fragment");
  const size_t frags = static_cast<size_t>(num_fragments());
  if (Status s = shape("bootstrap_obs", bootstrap_obs.size(), frags * obs_dim); !s.ok()) return s;
  if (Status s = shape("bootstrap_extra", bootstrap_extra.size(), frags * extra_dim); !s.ok())
    return s;
  size_t at = 0;
  const std::pair<const char*, const std::vector<float>*> fields[] = {
      {"obs", &obs},
      {"actions", &actions},
      {"behaviour_logp", &behaviour_logp},
      {"behaviour_dist", &behaviour_dist},
      {"reward", &reward},
      {"reward_neighbour", &reward_neighbour},
      {"reward_global", &reward_global},
      {"lcf", &lcf},
      {"critic_extra", &critic_extra},
      {"bootstrap_obs", &bootstrap_obs},
      {"bootstrap_extra", &bootstrap_extra}};
  for (const auto& [name, values] : fields)
    if (!AllFinite(*values, &at))
      return Status::Invalid(std::string("batch field ") + name + " holds a non-finite value at " +
                             std::to_string(at));
  return Status::Ok();
}

void TrainBatch::Append(const TrainBatch& o) {
  const int base = size();
  if (fragment_begin.empty()) fragment_begin.push_back(0);
  auto cat = [](auto& a, const auto& b) { a.insert(a.end(), b.begin(), b.end()); };
  cat(obs, o.obs);
  cat(actions, o.actions);
  cat(behaviour_logp, o.behaviour_logp);
  cat(behaviour_dist, o.behaviour_dist);
  cat(reward, o.reward);
  cat(reward_neighbour, o.reward_neighbour);
  cat(reward_global, o.reward_global);
  cat(terminated, o.terminated);
  cat(truncated, o.truncated);
  cat(lcf, o.lcf);
  cat(critic_extra, o.critic_extra);
  for (int f = 1; f < static_cast<int>(o.fragment_begin.size()); ++f)
    fragment_begin.push_back(base + o.fragment_begin[f]);
  cat(bootstrap_obs, o.bootstrap_obs);
  cat(bootstrap_extra, o.bootstrap_extra);
}

}  // namespace copo::learner
