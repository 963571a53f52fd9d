"""copo: the CoPO traffic simulator and trained policies from Python.

    import copo
    env = copo.ParallelEnv("intersection", num_agents=10)   # PettingZoo ParallelEnv API
    obs, infos = env.reset(seed=0)
    while env.agents:
        actions = {a: env.action_space(a).sample() for a in env.agents}
        obs, rewards, terminations, truncations, infos = env.step(actions)

    venv = copo.VectorEnv("intersection", num_envs=8)       # NumPy in, NumPy out
    policy = copo.load_policy("tests/data/published/ippo_inter.npz")

Settings are proto::EnvConfig's fields (proto/env_config.proto) by name; copo.SETTINGS lists
them (all but those only training reads, which are refused). The C++ core is copo._copo.
docs/python.md is the user guide.
"""

from ._copo import Env as _Env
from ._copo import Policy as _Policy
from ._copo import VectorEnv as _VectorEnv
from ._copo import event_names as _event_names
from ._copo import obs_dim_of as _obs_dim_of
from ._copo import scenario_names as _scenario_names
from ._copo import setting_names as _setting_names
from ._copo import __version__
from ._spaces import Box
from ._parallel import ParallelEnv
from ._vector import VectorEnv
from ._policy import LoadedPolicy, load_policy
from ._window import NoDisplayError

SCENARIOS = tuple(_scenario_names())
SETTINGS = tuple(_setting_names())
# Codes of info["event"] / the VectorEnv's info["event"] array.
EVENTS = tuple(_event_names())

__all__ = [
    "Box",
    "EVENTS",
    "LoadedPolicy",
    "NoDisplayError",
    "ParallelEnv",
    "SCENARIOS",
    "SETTINGS",
    "VectorEnv",
    "load_policy",
    "__version__",
]
