"""PettingZoo 1.24.3's and Gymnasium 0.29.1's checks, unmodified, on every scenario.

A check passes when it raises nothing and warns nothing, bar one: PettingZoo recommends
names like "player_0", and copo keeps MetaDrive's "agent0".
"""

import os
import shutil
import subprocess
import sys
import types
import warnings

import numpy as np
import pytest

import copo
import gymnasium
from gymnasium.utils import passive_env_checker as gym_checks
from gymnasium.utils.env_checker import data_equivalence
from pettingzoo.test import (api_test, max_cycles_test, parallel_api_test, parallel_seed_test,
                             render_test)
from pettingzoo.utils import parallel_to_aec

SCENARIOS = ["intersection", "roundabout", "tollgate", "bottleneck", "parkinglot"]
NAME_ADVICE = 'We recommend agents to be named in the format <descriptor>_<number>, like "player_0"'


def run_clean(check, allowed=()):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check()
    left = sorted({str(w.message) for w in caught} - set(allowed))
    assert not left, f"warnings: {left}"


def test_spaces_are_gymnasiums():
    env = copo.ParallelEnv("intersection")
    assert isinstance(env.observation_space("agent0"), gymnasium.spaces.Box)
    assert isinstance(env.action_space("agent0"), gymnasium.spaces.Box)


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_parallel_api(scenario):
    # 5,000 cycles: whole episodes, so the end-of-episode checks on possible_agents run.
    env = copo.ParallelEnv(scenario)
    run_clean(lambda: parallel_api_test(env, num_cycles=5000))
    assert not env.agents  # the episode did end
    assert env.possible_agents[:env._env.num_agents] == [f"agent{i}" for i in
                                                          range(env._env.num_agents)]


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_aec_api(scenario):
    run_clean(lambda: api_test(parallel_to_aec(copo.ParallelEnv(scenario)), num_cycles=1000),
              allowed=[NAME_ADVICE])


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_parallel_seed(scenario):
    run_clean(lambda: parallel_seed_test(lambda: copo.ParallelEnv(scenario)))


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_max_cycles(scenario):
    # PettingZoo's max_cycles is copo's episode cap.
    mod = types.SimpleNamespace(
        parallel_env=lambda max_cycles: copo.ParallelEnv(scenario, max_episode_steps=max_cycles),
        env=lambda max_cycles: parallel_to_aec(
            copo.ParallelEnv(scenario, max_episode_steps=max_cycles)))
    run_clean(lambda: max_cycles_test(mod))


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_render(scenario):
    # render_test opens render_mode="human": a display is needed, so it runs under Xvfb
    # (scripts/install_deps.sh installs it; without it this fails, saying so).
    assert shutil.which("xvfb-run"), "xvfb-run not found: run scripts/install_deps.sh (Debian's xvfb)"
    here = os.path.dirname(os.path.abspath(__file__))
    child = f"""
import sys, warnings
sys.path.insert(0, {here!r})
import conftest  # the vendored PettingZoo and Gymnasium first
import copo
from pettingzoo.test import render_test
from pettingzoo.utils import parallel_to_aec
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    render_test(lambda render_mode=None: parallel_to_aec(
        copo.ParallelEnv({scenario!r}, render_mode=render_mode)))
assert not caught, [str(w.message) for w in caught]
print("render_test passed")
"""
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    r = subprocess.run(["xvfb-run", "-a", sys.executable, "-c", child], capture_output=True,
                       text=True, timeout=300, env=env)
    assert r.returncode == 0 and "render_test passed" in r.stdout, r.stdout + r.stderr


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_gymnasium_spaces(scenario):
    # Gymnasium's own space and observation checks, on every agent's observations of a
    # whole episode under random actions.
    env = copo.ParallelEnv(scenario)

    def check():
        rng = np.random.default_rng(0)
        for a in env.possible_agents[:3]:
            gym_checks.check_observation_space(env.observation_space(a))
            gym_checks.check_action_space(env.action_space(a))
        obs, _ = env.reset(seed=1)
        for a, o in obs.items():
            gym_checks.check_obs(o, env.observation_space(a), "reset")
        steps = 0
        while env.agents:
            acts = {a: rng.uniform(-1, 1, 2).astype(np.float32) for a in env.agents}
            obs, *_ = env.step(acts)
            for a, o in obs.items():
                gym_checks.check_obs(o, env.observation_space(a), "step")
            steps += 1
        assert steps > 100

    run_clean(check)


@pytest.mark.parametrize("scenario", SCENARIOS)
def test_seed_to_the_end_of_whole_episodes(scenario):
    # PettingZoo's parallel_seed_test stops after one step; here two envs of one seed run a
    # whole episode with the same seeded actions and must agree at every step.
    e1, e2 = copo.ParallelEnv(scenario), copo.ParallelEnv(scenario)
    for episode in range(1):
        o1, i1 = e1.reset(seed=42 + episode)
        o2, i2 = e2.reset(seed=42 + episode)
        assert data_equivalence((o1, i1), (o2, i2))
        for k, a in enumerate(e1.agents):
            e1.action_space(a).seed(7 + k)
        steps = 0
        while e1.agents:
            assert e1.agents == e2.agents
            space = e1.action_space(e1.agents[0])  # one object shared by all agents
            acts = {a: space.sample() for a in e1.agents}
            r1, r2 = e1.step(acts), e2.step(acts)
            assert data_equivalence(r1, r2), f"step {steps} of episode {episode} differs"
            steps += 1
        assert not e2.agents and steps > 100
        assert set(e1.possible_agents) == set(e2.possible_agents)
