"""Every public class, method, property and function of the copo package says what it does."""

import inspect

import copo

CLASSES = [copo.ParallelEnv, copo.VectorEnv, copo.LoadedPolicy]


def members(cls):
    for name, obj in vars(cls).items():
        if name.startswith("_") and name != "__call__":
            continue
        if isinstance(obj, property) or inspect.isfunction(obj):
            yield name, obj


def test_every_public_member_has_a_docstring():
    missing = [f"{cls.__name__}.{name}" for cls in CLASSES for name, obj in members(cls)
               if not (obj.__doc__ or "").strip()]
    assert not missing, f"no docstring: {missing}"
    for cls in CLASSES:
        assert len((cls.__doc__ or "").strip()) > 100, cls
    for fn in (copo.load_policy,):
        assert (fn.__doc__ or "").strip(), fn
    assert (copo.__doc__ or "").strip()


def test_the_methods_users_reach_for_are_there():
    # The names of PettingZoo's ParallelEnv and of EnvPool's async API.
    for name in ("reset", "step", "observation_space", "action_space", "render", "state",
                 "close"):
        assert name in dict(members(copo.ParallelEnv)), name
    for name in ("reset", "step", "async_reset", "send", "recv", "render", "close", "seeds",
                 "num_ready"):
        assert name in dict(members(copo.VectorEnv)), name
    assert len(list(members(copo.VectorEnv))) >= 9
