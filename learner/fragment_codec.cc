#include "learner/fragment_codec.h"

namespace copo::learner {
namespace {

template <typename Field, typename Vec>
void Put(const Vec& v, Field* f) {
  f->Assign(v.begin(), v.end());
}

template <typename Field, typename Vec>
void Take(const Field& f, Vec* v) {
  v->insert(v->end(), f.begin(), f.end());
}

}  // namespace

void BatchToProto(const TrainBatch& b, proto::FragmentBatch* out) {
  out->set_obs_dim(b.obs_dim);
  out->set_act_dim(b.act_dim);
  out->set_extra_dim(b.extra_dim);
  Put(b.obs, out->mutable_obs());
  Put(b.actions, out->mutable_actions());
  Put(b.behaviour_logp, out->mutable_behaviour_logp());
  Put(b.behaviour_dist, out->mutable_behaviour_dist());
  Put(b.reward, out->mutable_reward());
  Put(b.reward_neighbour, out->mutable_reward_neighbour());
  Put(b.reward_global, out->mutable_reward_global());
  Put(b.terminated, out->mutable_terminated());
  Put(b.truncated, out->mutable_truncated());
  Put(b.lcf, out->mutable_lcf());
  Put(b.critic_extra, out->mutable_critic_extra());
  Put(b.fragment_begin, out->mutable_fragment_begin());
  Put(b.bootstrap_obs, out->mutable_bootstrap_obs());
  Put(b.bootstrap_extra, out->mutable_bootstrap_extra());
}

void AppendProto(const proto::FragmentBatch& in, TrainBatch* b) {
  if (b->fragment_begin.empty()) {
    b->obs_dim = in.obs_dim();
    b->act_dim = in.act_dim();
    b->extra_dim = in.extra_dim();
    b->fragment_begin.push_back(0);
  }
  const int base = b->size();
  Take(in.obs(), &b->obs);
  Take(in.actions(), &b->actions);
  Take(in.behaviour_logp(), &b->behaviour_logp);
  Take(in.behaviour_dist(), &b->behaviour_dist);
  Take(in.reward(), &b->reward);
  Take(in.reward_neighbour(), &b->reward_neighbour);
  Take(in.reward_global(), &b->reward_global);
  Take(in.terminated(), &b->terminated);
  Take(in.truncated(), &b->truncated);
  Take(in.lcf(), &b->lcf);
  Take(in.critic_extra(), &b->critic_extra);
  for (int f = 1; f < in.fragment_begin_size(); ++f)
    b->fragment_begin.push_back(base + in.fragment_begin(f));
  Take(in.bootstrap_obs(), &b->bootstrap_obs);
  Take(in.bootstrap_extra(), &b->bootstrap_extra);
}

}  // namespace copo::learner
