"""ParallelEnv: PettingZoo's ParallelEnv API over one copo environment (no pettingzoo import)."""

import numpy as np

from ._copo import Env as _Env
from ._copo import event_names as _event_names
from ._copo import setting_names as _setting_names
from ._spaces import Box

_EVENTS = _event_names()
_SETTINGS = frozenset(_setting_names())
# Settings that change the observation or action space cannot change between episodes.
_SPACE_SETTINGS = frozenset({"lidar_beams"})
RENDER_MODES = ("human", "rgb_array")
NON_FINITE_ACTIONS = ("raise", "zero")


def _name(agent_id):
    return f"agent{int(agent_id)}"


def check_non_finite_action(value):
    if value not in NON_FINITE_ACTIONS:
        raise ValueError(f"non_finite_action must be one of {', '.join(NON_FINITE_ACTIONS)}; "
                         f"got {value!r}")
    return value == "zero"


class ParallelEnv:
    """copo.ParallelEnv(scenario, render_mode=None, non_finite_action="raise", **settings).

    Agents are named "agent<id>", ids counting up within an episode as vehicles spawn
    (MetaDrive's names). Agents leave when they succeed, crash, leave the road (terminated)
    or reach their horizon / the episode's cap (truncated); new ones appear by respawning.
    step() returns its five dicts keyed by the agents that acted, including those that ended
    (their final observation), plus the agents that appeared in this step (observation,
    reward 0, not terminated, not truncated), as MetaDrive's multi-agent envs do.

    possible_agents: the agents of the current episode so far, in the order they appeared
    (one list object, updated in place). An episode starts with agent0 .. agent<n-1> and
    names each respawned vehicle anew, so its full list is known only at its end, where
    possible_agents is exactly the agents that ended in it.

    Actions are (steer, throttle) pairs; values outside [-1, 1] are clipped to it, as
    MetaDrive clips them. A NaN or infinite action raises ValueError naming the agent, or
    with non_finite_action="zero" is replaced by (0, 0), counted in non_finite_actions and
    marked in that agent's info ("non_finite_action": True).

    render_mode: None, "rgb_array" (render() returns the frame) or "human" (a window shows
    every frame from reset() and step() on; where no display exists, making the env raises
    copo.NoDisplayError saying so).
    """

    metadata = {
        "render_modes": list(RENDER_MODES),
        "name": "copo_v0",
        "is_parallelizable": True,
        "render_fps": 10,  # one env step is 0.1 s
    }

    def __init__(self, scenario, render_mode=None, non_finite_action="raise", **settings):
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ValueError(f"render_mode must be None or one of {', '.join(RENDER_MODES)}; "
                             f"got {render_mode!r}")
        self._zero_non_finite = check_non_finite_action(non_finite_action)
        self._settings_given = dict(settings)
        self._env = _Env(scenario, settings, self._zero_non_finite)
        self.scenario = scenario
        self.render_mode = render_mode
        self.non_finite_action = non_finite_action
        self.settings = self._env.settings
        self._non_finite_before = 0
        # Every episode starts with these agents; respawns add to the list as they come.
        self.possible_agents = [_name(i) for i in range(self._env.num_agents)]
        self.agents = []
        # Every observation feature is clipped to [0, 1] (as MetaDrive's).
        self._obs_space = Box(0.0, 1.0, (self._env.obs_dim,), np.float32)
        self._act_space = Box(-1.0, 1.0, (2,), np.float32)
        self._next_seed = 0
        self._seed = None
        self._window = None
        if render_mode == "human":
            from ._window import Window
            self._window = Window(f"copo {scenario}")

    # --- PettingZoo's ParallelEnv API ---

    def observation_space(self, agent):
        """The Box [0, 1]^obs_dim of every agent (the same object each call)."""
        return self._obs_space

    def action_space(self, agent):
        """The Box [-1, 1]^2 of (steer, throttle) of every agent (the same object each call)."""
        return self._act_space

    @property
    def observation_spaces(self):
        """{agent: observation space} over possible_agents."""
        return {a: self._obs_space for a in self.possible_agents}

    @property
    def action_spaces(self):
        """{agent: action space} over possible_agents."""
        return {a: self._act_space for a in self.possible_agents}

    @property
    def num_agents(self):
        """The number of live agents."""
        return len(self.agents)

    @property
    def max_num_agents(self):
        """len(possible_agents), as PettingZoo defines it."""
        return len(self.possible_agents)

    def reset(self, seed=None, options=None):
        """-> (observations, infos). seed None: the next of 0, 1, 2, ... (reproducible).

        options: a dict. Its keys that are settings (copo.SETTINGS, except lidar_beams,
        which changes the observation space) apply to this episode only, over the settings
        the env was made with; a value of the wrong type or range raises ValueError naming
        the key. Other keys are ignored, as PettingZoo's checks expect of an env.
        """
        if seed is None:
            seed = self._next_seed
        seed = int(seed)
        if seed < 0:
            raise ValueError(f"seed must be >= 0, got {seed}")
        self._configure(options)
        self._next_seed = seed + 1
        self._seed = seed
        self._env.reset(seed)
        ids = self._env.agent_ids()
        obs = self._env.observations()
        self.agents = [_name(i) for i in ids]
        self._ids = {a: int(i) for a, i in zip(self.agents, ids)}
        self.possible_agents[:] = self.agents
        self._show()
        return ({a: obs[k] for k, a in enumerate(self.agents)}, {a: {} for a in self.agents})

    def _configure(self, options):
        if options is None:
            options = {}
        if not isinstance(options, dict):
            raise ValueError(f"reset options must be a dict or None, got {type(options).__name__}")
        episode = {k: v for k, v in options.items() if k in _SETTINGS}
        for k in episode:
            if k in _SPACE_SETTINGS:
                raise ValueError(f"reset option '{k}' changes the observation space; give it "
                                 f"when making the env")
        wanted = {**self._settings_given, **episode}
        if wanted == self._settings_now():
            return
        try:
            env = _Env(self.scenario, wanted, self._zero_non_finite)
        except (TypeError, ValueError) as e:
            raise ValueError(f"reset options: {e}") from None
        self._non_finite_before += self._env.non_finite_actions
        self._env = env
        self._env_settings = wanted
        self.settings = env.settings

    def _settings_now(self):
        return getattr(self, "_env_settings", self._settings_given)

    def step(self, actions):
        """actions: {agent: (steer, throttle)} for every live agent.

        -> (observations, rewards, terminations, truncations, infos), each keyed by the
        agents that acted and those that appeared in this step.
        """
        if self._seed is None:
            raise ValueError("call reset() before step()")
        if not isinstance(actions, dict):
            raise TypeError(f"actions must be a dict keyed by agent, got {type(actions).__name__}")
        unknown = [a for a in actions if a not in self._ids]
        if unknown:
            raise ValueError(f"actions for agents that are not live: {sorted(unknown)[:5]}")
        missing = [a for a in self.agents if a not in actions]
        if missing:
            raise ValueError(f"no action for live agents {missing[:5]} ({len(missing)} in all)")
        batch = np.empty((len(self.agents), 2), np.float32)
        for k, a in enumerate(self.agents):
            act = np.asarray(actions[a], dtype=np.float32)
            if act.shape != (2,):
                raise ValueError(f"the action of {a} must have shape (2,) (steer, throttle), "
                                 f"got {act.shape}")
            batch[k] = act
        out = self._env.step(batch)

        obs, rewards, terms, truncs, infos = {}, {}, {}, {}, {}
        events, pos = out["event"], out["pos"]
        for k, agent_id in enumerate(out["ids"]):
            a = _name(agent_id)
            obs[a] = out["obs"][k]
            rewards[a] = float(out["reward"][k])
            terms[a] = bool(out["terminated"][k])
            truncs[a] = bool(out["truncated"][k])
            ev = _EVENTS[events[k]]
            infos[a] = {
                "event": ev,
                "arrive_dest": ev == "success",
                "crash_vehicle": ev == "crash_vehicle",
                "crash_object": ev == "crash_object",
                "out_of_road": ev == "out_of_road",
                "max_step": ev == "horizon",
                "position": (float(pos[k, 0]), float(pos[k, 1])),
                "heading": float(out["heading"][k]),
                "speed": float(out["speed"][k]),
                "episode_length": int(out["steps"][k]),
            }
        for agent_id in out["non_finite_replaced"]:
            infos[_name(agent_id)]["non_finite_action"] = True
        ids = self._env.agent_ids()
        next_obs = self._env.observations()
        self.agents = [_name(i) for i in ids]
        self._ids = {a: int(i) for a, i in zip(self.agents, ids)}
        for k, a in enumerate(self.agents):
            if a not in obs:  # appeared in this step
                obs[a] = next_obs[k]
                rewards[a] = 0.0
                terms[a] = False
                truncs[a] = False
                infos[a] = {"event": "none", "spawned": True}
                self.possible_agents.append(a)
        self._show()
        return obs, rewards, terms, truncs, infos

    def render(self, long_side_px=800):
        """rgb_array / None mode: the current state as an H x W x 3 uint8 array (render/'s
        picture). human mode: draws it in the window and returns None."""
        if self.render_mode == "human":
            self._window.show(self._env.render(long_side_px))
            return None
        return self._env.render(long_side_px)

    def _show(self):
        if self._window is not None:
            self._window.show(self._env.render(800))

    def state(self):
        """Not offered: copo has no global state observation (raises NotImplementedError)."""
        raise NotImplementedError("copo has no global state observation")

    def close(self):
        """Closes the window of render_mode="human"; the env itself holds nothing to free."""
        if self._window is not None:
            self._window.close()
            self._window = None

    # --- copo extras ---

    @property
    def obs_dim(self):
        """The observation size of the scenario and settings."""
        return self._env.obs_dim

    @property
    def episode_step(self):
        """Env steps taken in the current episode."""
        return self._env.episode_step

    @property
    def non_finite_actions(self):
        """How many NaN / infinite actions non_finite_action="zero" replaced by (0, 0)."""
        return self._non_finite_before + self._env.non_finite_actions

    @property
    def window(self):
        """The window of render_mode="human" (None otherwise)."""
        return self._window

    @property
    def unwrapped(self):
        """The env itself (PettingZoo's wrappers' convention)."""
        return self

    def __repr__(self):
        return f"copo.ParallelEnv({self.scenario!r}, num_agents={self._env.num_agents})"
