"""load_policy: a trained population's shared policy as a callable on NumPy arrays."""

import os

import numpy as np

from ._copo import Policy as _CorePolicy
from ._copo import obs_dim_of as _obs_dim_of


class LoadedPolicy:
    """policy(obs [n, obs_dim], lcf=None) -> actions [n, 2].

    The core is the rollout worker's LearnedPolicy (the one `copo eval` drives with), so
    one rule picks the LCF. Deterministic (the Gaussian's mean) unless stochastic=True;
    clipped to [-1, 1] unless clip=False, which gives the network's output as it is, as
    the CoPO authors' evaluation code does (the env clips actions to [-1, 1] either way).
    Both can be set here per call or in load_policy.

    lcf: per-row LCF phi in [-1, 1] (1 = 90 deg) for CoPO policies; None gives every row
    lcf_mean: for a .npz the file's copo/lcf_mean (copo's exports), else the authors'
    published mean for their files (copo_inter.npz 0.368, ...), else 0; for a checkpoint
    the centre of the population's LCF distribution. draw_lcf(n) draws n from it.
    """

    def __init__(self, core, stochastic, clip):
        self._core = core
        self.stochastic = bool(stochastic)
        self.clip = bool(clip)
        self.algorithm = core.algorithm
        self.obs_dim = core.obs_dim
        self.scenario = core.scenario  # None for a .npz (it does not say)
        self.takes_lcf = core.takes_lcf
        self.lcf_mean = core.lcf_mean if core.takes_lcf else None
        self.source = core.source

    def __call__(self, obs, lcf=None, stochastic=None, clip=None):
        """obs [n, obs_dim] (or one row) -> actions [n, 2] (or one pair)."""
        obs = np.asarray(obs, dtype=np.float32)
        single = obs.ndim == 1
        if single:
            obs = obs[None, :]
        if lcf is not None:
            lcf = np.atleast_1d(np.asarray(lcf, dtype=np.float32))
        st = self.stochastic if stochastic is None else bool(stochastic)
        cl = self.clip if clip is None else bool(clip)
        out = self._core.act(obs, lcf, st, cl)
        return out[0] if single else out

    def act_dict(self, observations, lcf=None, stochastic=None, clip=None):
        """{agent: obs} -> {agent: action}, for ParallelEnv; lcf an optional {agent: phi}."""
        agents = list(observations)
        if not agents:
            return {}
        obs = np.stack([observations[a] for a in agents])
        phi = None if lcf is None else np.array([lcf[a] for a in agents], np.float32)
        acts = self(obs, phi, stochastic, clip)
        return {a: acts[k] for k, a in enumerate(agents)}

    def draw_lcf(self, n):
        """n LCFs (phi units) drawn from the population's distribution (zeros without LCF)."""
        return self._core.draw_lcf(int(n))

    def seed(self, seed):
        """Restarts the policy's random numbers (stochastic actions, draw_lcf) from seed."""
        self._core.seed(int(seed))

    def check_env(self, env):
        """Raises ValueError when the policy does not fit env (a scenario name or an env)."""
        _check(self, env)

    def __repr__(self):
        return (f"copo.LoadedPolicy({self.algorithm!r}, obs_dim={self.obs_dim}, "
                f"scenario={self.scenario!r})")


def _scenario_of(env):
    if env is None or isinstance(env, str):
        return env
    return getattr(env, "scenario")


def _check(policy, env):
    scenario = _scenario_of(env)
    if scenario is None:
        return
    settings = getattr(env, "settings", None) or {}
    # Only the settings that change the observation size matter here.
    shape_keys = {"lidar_beams"}
    obs_dim = _obs_dim_of(scenario, {k: v for k, v in settings.items() if k in shape_keys})
    if policy.scenario is not None and policy.scenario != scenario:
        raise ValueError(f"{policy.source}: its population was trained on '{policy.scenario}', "
                         f"not '{scenario}'")
    if policy.obs_dim != obs_dim:
        raise ValueError(f"{policy.source}: the policy takes observations of size "
                         f"{policy.obs_dim}, the '{scenario}' env has {obs_dim}")


def load_policy(path, env=None, stochastic=False, seed=0, clip=True, lcf_mean=None):
    """A results folder, a checkpoints/ folder, a checkpoint file (.pb) or a .npz policy.

    env: a scenario name or an env (ParallelEnv / VectorEnv) the policy must fit; a
    checkpoint of another scenario, or a policy of another observation size, is refused
    with ValueError. A .npz's observation size is its input size (less one for CoPO's LCF).
    stochastic / clip: the defaults of the returned policy's calls (LoadedPolicy).
    lcf_mean: for a CoPO .npz, the LCF of rows called without lcf, over the file's own.
    """
    path = os.fspath(path)
    if not os.path.exists(path):
        raise FileNotFoundError(f"no such file or folder: {path}")
    obs_dim = 0
    scenario = _scenario_of(env)
    if path.endswith(".npz") and scenario is not None:
        obs_dim = _obs_dim_of(scenario, {})
    try:
        core = _CorePolicy.load(path, obs_dim, int(seed),
                                None if lcf_mean is None else float(lcf_mean))
    except ValueError as e:
        if not obs_dim:
            raise
        raise ValueError(f"{e} (the '{scenario}' env)") from None
    policy = LoadedPolicy(core, stochastic, clip)
    _check(policy, env)
    return policy
