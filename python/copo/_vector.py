"""VectorEnv: num_envs environments on worker threads, NumPy arrays in and out (EnvPool style)."""

import numpy as np

from ._copo import VectorEnv as _CoreVectorEnv
from ._copo import setting_names as _setting_names
from ._parallel import check_non_finite_action
from ._spaces import Box

_SETTINGS = frozenset(_setting_names())


class VectorEnv:
    """copo.VectorEnv(scenario, num_envs, num_threads=1, batch_size=None, render_mode=None,
    non_finite_action="raise", **settings).

    Every array is (k, max_agents, ...) for the k envs a call is about (all num_envs unless
    env_id says otherwise; batch_size for recv()), max_agents the num_agents setting (the
    cap on live vehicles). An agent keeps its row ("slot") while it lives; info["mask"]
    marks the slots that hold an agent to act, info["agent_id"] its id (-1: empty), and
    info["env_id"] which env each first-axis row is.

    Synchronous: reset() -> (obs, info); step(actions) -> (obs, reward, terminated,
    truncated, info). Asynchronous (EnvPool's): async_reset(), then loop recv() ->
    the same five as step() for the first batch_size envs to finish, and send(actions,
    info["env_id"]). The worker threads (num_threads) never hold the GIL: they step the
    envs that were sent while Python computes the next actions.

    In a step's result, reward / terminated / truncated / info["final_obs"] /
    info["event"] belong to the agents that took the actions (info["acted"]); obs, mask
    and agent_id to the agents that act next. A slot whose agent ended may be taken by a
    new agent in the same step (then obs there is the newcomer's first observation, as in
    gymnasium's autoreset). An env whose episode ended (info["env_done"]) is reset at once,
    with its next seed. In recv()'s result of a reset, reward is 0 and acted False.

    Seeds: env e's k-th episode from base seed b has seed b + k * num_envs; reset(seed=s)
    gives env e the base s + e, reset(seed=[...]) one base per env, seed=None each env's
    next episode (a new VectorEnv starts from base e). Rows without an agent are zeros,
    and their actions are ignored. Actions are clipped to [-1, 1] as MetaDrive does; a
    NaN or infinite action of a live agent raises ValueError naming the env and agent, or
    with non_finite_action="zero" becomes (0, 0), counted in non_finite_actions.
    """

    def __init__(self, scenario, num_envs, num_threads=1, batch_size=None, render_mode=None,
                 non_finite_action="raise", **settings):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        zero = check_non_finite_action(non_finite_action)
        num_envs = int(num_envs)
        batch_size = num_envs if batch_size is None else int(batch_size)
        self._core = _CoreVectorEnv(scenario, num_envs, int(num_threads), batch_size, zero,
                                    render_mode == "rgb_array", settings)
        self.scenario = scenario
        self.render_mode = render_mode
        self.num_envs = self._core.num_envs
        self.num_threads = self._core.num_threads
        self.batch_size = self._core.batch_size
        self.max_agents = self._core.max_agents
        self.obs_dim = self._core.obs_dim
        self.settings = self._core.settings
        self.single_observation_space = Box(0.0, 1.0, (self.obs_dim,), np.float32)
        self.single_action_space = Box(-1.0, 1.0, (2,), np.float32)
        self.observation_space = Box(0.0, 1.0,
                                     (self.num_envs, self.max_agents, self.obs_dim), np.float32)
        self.action_space = Box(-1.0, 1.0, (self.num_envs, self.max_agents, 2), np.float32)

    def reset(self, seed=None, env_id=None, options=None):
        """Resets the envs env_id (None: all) -> (obs, info), rows in env_id's order.

        seed: None (each env's next episode), an int s (env e gets base seed s + e) or one
        int per env reset. options: a dict; a VectorEnv's settings are fixed when it is
        made, so a settings key raises ValueError naming it, and other keys are ignored.
        """
        _check_options(options)
        return self._core.reset(_seed_arg(seed), _ids(env_id))

    def step(self, actions, env_id=None):
        """Steps the envs env_id (None: all) with actions (len(env_id), max_agents, 2) and
        waits for them -> (obs, reward, terminated, truncated, info)."""
        return self._core.step(actions, _ids(env_id))

    def async_reset(self, seed=None):
        """Starts resetting every env (seed as in reset()) and returns at once; recv() then
        gives their first observations, batch_size envs at a time."""
        self._core.async_reset(_seed_arg(seed))

    def send(self, actions, env_id=None):
        """Starts stepping the envs env_id (None: all; each idle: received, not in flight)
        with actions (len(env_id), max_agents, 2) and returns at once."""
        self._core.send(actions, _ids(env_id))

    def recv(self):
        """Waits for the first batch_size envs to finish their reset or step -> (obs,
        reward, terminated, truncated, info), rows in the order they finished
        (info["env_id"]). ValueError when fewer than batch_size envs are in flight."""
        return self._core.recv()

    def render(self, env_id=0, long_side_px=800):
        """Env env_id's current state as an H x W x 3 uint8 array (needs
        render_mode="rgb_array"; the env must not be in flight)."""
        return self._core.render(int(env_id), int(long_side_px))

    @property
    def seeds(self):
        """The seed of each env's current episode (uint64, num_envs)."""
        return self._core.seeds

    @property
    def num_ready(self):
        """How many envs' results wait for recv() now (polling it never blocks)."""
        return self._core.num_ready

    @property
    def non_finite_actions(self):
        """How many NaN / infinite actions non_finite_action="zero" replaced by (0, 0)."""
        return self._core.non_finite_actions

    def close(self):
        """Stops the worker threads; the VectorEnv cannot be used after it."""
        self._core = _Closed()

    def __repr__(self):
        return (f"copo.VectorEnv({self.scenario!r}, num_envs={self.num_envs}, "
                f"max_agents={self.max_agents}, batch_size={self.batch_size})")


class _Closed:
    def __getattr__(self, name):
        raise ValueError("this VectorEnv is closed")


def _ids(env_id):
    if env_id is None:
        return None
    return np.atleast_1d(np.asarray(env_id))


def _seed_arg(seed):
    if seed is None or isinstance(seed, (int, np.integer)):
        return None if seed is None else int(seed)
    return np.asarray(seed)


def _check_options(options):
    if options is None:
        return
    if not isinstance(options, dict):
        raise ValueError(f"reset options must be a dict or None, got {type(options).__name__}")
    fixed = sorted(k for k in options if k in _SETTINGS)
    if fixed:
        raise ValueError(f"reset option '{fixed[0]}' is a setting, and a VectorEnv's settings "
                         f"are fixed when it is made")
