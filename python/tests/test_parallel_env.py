"""ParallelEnv: PettingZoo's ParallelEnv contract on copo's scenarios."""

import numpy as np
import pytest

import copo


def random_actions(env, rng):
    # Random steering at mostly full throttle: agents crash, succeed and respawn quickly.
    return {a: np.array([rng.uniform(-1, 1), rng.uniform(0.5, 1)], np.float32) for a in env.agents}


def short_env(**kw):
    # A short agent horizon and crashed vehicles removed at once: agents leave (terminated or
    # truncated) and respawn within a few steps.
    settings = dict(num_agents=8, horizon=40, max_episode_steps=120, dead_vehicle_time_s=0.2)
    settings.update(kw)
    return copo.ParallelEnv("intersection", **settings)


def test_reset_contract():
    env = short_env()
    obs, infos = env.reset(seed=3)
    assert env.agents and set(obs) == set(env.agents) == set(infos)
    assert len(env.agents) == env.num_agents == 8
    assert set(env.agents) <= set(env.possible_agents)
    space = env.observation_space(env.agents[0])
    for a, o in obs.items():
        assert o.shape == space.shape == (env.obs_dim,)
        assert o.dtype == np.float32
        assert space.contains(o)
    act = env.action_space(env.agents[0])
    assert act.shape == (2,)
    assert np.all(act.low == -1) and np.all(act.high == 1)
    sample = act.sample()
    assert sample.shape == (2,) and act.contains(sample)


@pytest.mark.parametrize("scenario", copo.SCENARIOS)
def test_every_scenario_steps(scenario):
    env = copo.ParallelEnv(scenario, max_episode_steps=5)
    obs, _ = env.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(5):
        obs, rew, term, trunc, info = env.step(random_actions(env, rng))
        for o in obs.values():
            assert o.shape == env.observation_space(None).shape
    assert env.agents == []


def test_step_contract_agents_appear_and_leave():
    env = short_env()
    env.reset(seed=1)
    rng = np.random.default_rng(1)
    seen_leave = seen_appear = False
    steps = 0
    while env.agents:
        before = set(env.agents)
        obs, rew, term, trunc, info = env.step(random_actions(env, rng))
        steps += 1
        keys = set(obs)
        assert keys == set(rew) == set(term) == set(trunc) == set(info)
        ended = {a for a in keys if term[a] or trunc[a]}
        appeared = set(env.agents) - before
        assert ended <= before
        assert not (term.keys() - keys)
        # The agents now live: those that acted and did not end, plus the newcomers.
        assert set(env.agents) == (before - ended) | appeared
        assert keys == before | appeared
        for a in appeared:
            assert info[a].get("spawned") and rew[a] == 0.0 and not term[a] and not trunc[a]
            assert a in env.possible_agents
        for a in ended:
            assert a not in env.agents
            assert info[a]["event"] != "none"
            assert term[a] != trunc[a]
            assert trunc[a] == (info[a]["event"] == "horizon")
        assert all(np.isfinite(r) for r in rew.values())
        for a in env.agents:
            assert obs[a].shape == (env.obs_dim,)
        seen_leave |= bool(ended)
        seen_appear |= bool(appeared)
    assert seen_leave and seen_appear
    assert steps == env.episode_step <= 120


def test_episode_cap_truncates_everyone():
    env = copo.ParallelEnv("roundabout", num_agents=6, max_episode_steps=10)
    env.reset(seed=0)
    zero = {a: np.zeros(2, np.float32) for a in env.agents}
    for _ in range(9):
        _, _, term, trunc, _ = env.step({a: np.zeros(2, np.float32) for a in env.agents})
    live = list(env.agents)
    _, _, term, trunc, _ = env.step({a: np.zeros(2, np.float32) for a in env.agents})
    assert live and all(trunc[a] for a in live)
    assert env.agents == []
    assert zero  # the env had agents


def rollout(env, seed, steps):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    trace = []
    for _ in range(steps):
        if not env.agents:
            break
        obs, rew, _, _, _ = env.step(random_actions(env, rng))
        trace.append({a: (obs[a].copy(), rew[a]) for a in sorted(obs)})
    return trace


def test_same_seed_same_observations():
    a = rollout(short_env(), 7, 60)
    b = rollout(short_env(), 7, 60)
    assert len(a) == len(b) == 60
    for sa, sb in zip(a, b):
        assert sa.keys() == sb.keys()
        for k in sa:
            np.testing.assert_array_equal(sa[k][0], sb[k][0])
            assert sa[k][1] == sb[k][1]
    c = rollout(short_env(), 8, 60)
    assert any(sa.keys() != sc.keys() or
               any(not np.array_equal(sa[k][0], sc[k][0]) for k in sa)
               for sa, sc in zip(a, c))


def test_reset_without_seed_is_reproducible():
    o1, _ = short_env().reset()
    o2, _ = short_env().reset()
    for k in o1:
        np.testing.assert_array_equal(o1[k], o2[k])


def test_bad_actions():
    env = short_env()
    with pytest.raises(ValueError, match="reset"):
        env.step({})
    env.reset(seed=0)
    acts = {a: np.zeros(2, np.float32) for a in env.agents}
    bad = dict(acts)
    bad[env.agents[0]] = np.zeros(3, np.float32)
    with pytest.raises(ValueError, match=r"\(2,\)"):
        env.step(bad)
    missing = dict(acts)
    del missing[env.agents[0]]
    with pytest.raises(ValueError, match="no action"):
        env.step(missing)
    with pytest.raises(ValueError, match="not live"):
        env.step({**acts, "agent999999": np.zeros(2)})
    with pytest.raises(TypeError):
        env.step([0.0, 0.0])
    env.step(acts)  # the env is still usable


def test_settings_and_scenarios():
    with pytest.raises(ValueError, match="valid: bottleneck, intersection"):
        copo.ParallelEnv("highway")
    with pytest.raises(TypeError, match="unknown setting 'num_agent'.*num_agents"):
        copo.ParallelEnv("intersection", num_agent=3)
    with pytest.raises(TypeError, match="takes an int"):
        copo.ParallelEnv("intersection", num_agents=2.5)
    with pytest.raises(ValueError):
        copo.ParallelEnv("intersection", num_agents=10000)
    with pytest.raises(ValueError, match="raycast, kinematic"):
        copo.ParallelEnv("intersection", dynamics="hover")
    env = copo.ParallelEnv("tollgate", num_agents=5, dynamics="kinematic", respawn=False,
                           lidar_range_m=30)
    assert env.settings["num_agents"] == 5
    assert env.settings["dynamics"] == "kinematic"
    assert env.settings["lidar_range_m"] == 30
    # Without respawning the names are exactly the agents at reset.
    assert len(env.possible_agents) == 5


def test_render_rgb():
    env = short_env()
    env.reset(seed=0)
    env.step({a: np.array([0.0, 1.0], np.float32) for a in env.agents})
    img = env.render()
    assert img.ndim == 3 and img.shape[2] == 3 and img.dtype == np.uint8
    assert max(img.shape[:2]) >= 800
    assert img.std() > 10  # roads and vehicles, not a blank canvas
    small = env.render(long_side_px=200)
    assert max(small.shape[:2]) < max(img.shape[:2])


def test_reset_options():
    env = short_env()
    # Keys that are no setting are ignored, as PettingZoo's api tests expect of an env.
    obs, _ = env.reset(seed=0, options={"options": 1, "anything": [1, 2]})
    ref, _ = short_env().reset(seed=0)
    assert set(obs) == set(ref)
    for a in obs:
        np.testing.assert_array_equal(obs[a], ref[a])
    # A setting acts for that episode only.
    env.reset(seed=0, options={"num_agents": 4, "horizon": 5})
    assert len(env.agents) == 4 and env.settings["horizon"] == 5
    for _ in range(5):
        _, _, _, trunc, _ = env.step({a: np.zeros(2, np.float32) for a in env.agents})
    assert trunc and all(trunc.values())  # the horizon of 5 steps ended every agent
    env.reset(seed=0)
    assert len(env.agents) == 8 and env.settings["horizon"] == 40
    with pytest.raises(ValueError, match="'horizon'.*takes an int"):
        env.reset(options={"horizon": "long"})
    with pytest.raises(ValueError, match="num_agents"):
        env.reset(options={"num_agents": 10000})
    # The ranges are the schema's, as copo train checks them (docs/settings.md).
    with pytest.raises(ValueError, match=r"horizon = 0 is out of range 1 \.\. 100000"):
        env.reset(options={"horizon": 0})
    with pytest.raises(ValueError, match=r"dead_vehicle_time_s = 61 is out of range 0 \.\. 60"):
        env.reset(options={"dead_vehicle_time_s": 61.0})
    with pytest.raises(ValueError, match="'lidar_beams' changes the observation space"):
        env.reset(options={"lidar_beams": 36})
    with pytest.raises(ValueError, match="must be a dict"):
        env.reset(options=[("horizon", 3)])
    env.reset(seed=1)  # still usable


def test_training_only_settings_are_refused():
    # neighbour_radius_m and neighbours_after_step shape CoPO's neighbourhood reward in
    # training; an env here never reads them, so taking them would do nothing.
    for key, value in (("neighbour_radius_m", 40.0), ("neighbours_after_step", True)):
        with pytest.raises(ValueError, match=f"'{key}' does nothing in a Python env"):
            copo.ParallelEnv("intersection", **{key: value})
        with pytest.raises(ValueError, match=f"'{key}' does nothing"):
            copo.VectorEnv("intersection", 1, **{key: value})
        assert key not in copo.SETTINGS
        assert key not in copo.ParallelEnv("intersection").settings


def test_render_mode_names_the_valid_ones():
    with pytest.raises(ValueError, match="human, rgb_array; got 'window'"):
        copo.ParallelEnv("intersection", render_mode="window")


def test_render_human_without_a_display(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(copo.NoDisplayError, match=r"needs a display.*\$DISPLAY is not set"):
        copo.ParallelEnv("intersection", render_mode="human")
    monkeypatch.setenv("DISPLAY", ":9999")  # nobody there
    with pytest.raises(copo.NoDisplayError, match="cannot open a window on display ':9999'"):
        copo.ParallelEnv("intersection", render_mode="human")


def test_render_human_shows_every_frame_in_a_window(xvfb, monkeypatch):
    from PIL import ImageGrab
    monkeypatch.setenv("DISPLAY", xvfb)
    env = short_env(render_mode="human")
    env.reset(seed=0)
    assert env.window.frames_shown == 1
    for _ in range(3):
        env.step({a: np.array([0.0, 1.0], np.float32) for a in env.agents})
    assert env.window.frames_shown == 4
    assert env.render() is None  # human mode draws, PettingZoo's convention
    assert env.window.frames_shown == 5
    # What the screen shows is the env's current picture, pixel for pixel.
    x, y, w, h = env.window.geometry()
    shown = np.asarray(ImageGrab.grab(bbox=(x, y, x + w, y + h), xdisplay=xvfb))[..., :3]
    frame = env._env.render(800)
    assert shown.shape == frame.shape
    np.testing.assert_array_equal(shown, frame)
    env.close()
    assert env.window is None


def test_non_finite_actions_are_refused_naming_the_agent():
    env = short_env()
    env.reset(seed=0)
    before = {a: o.copy() for a, o in env.reset(seed=0)[0].items()}
    for bad in (np.nan, np.inf, -np.inf):
        acts = {a: np.zeros(2, np.float32) for a in env.agents}
        acts[env.agents[2]] = np.array([0.0, bad], np.float32)
        with pytest.raises(ValueError, match=rf"the action of {env.agents[2]} is not finite"):
            env.step(acts)
    # Nothing was stepped: the same step still gives a seeded run's first step.
    assert env.episode_step == 0
    for a, o in before.items():
        np.testing.assert_array_equal(env._env.observations()[env.agents.index(a)], o)


def test_non_finite_actions_as_zero_when_asked():
    env = short_env(non_finite_action="zero")
    ref = short_env()
    env.reset(seed=0)
    ref.reset(seed=0)
    for step in range(30):
        acts = {a: np.array([0.1, 0.8], np.float32) for a in env.agents}
        zeroed = dict(acts)
        if step % 3 == 0:
            first = env.agents[0]
            acts[first] = np.array([np.nan, np.inf], np.float32)
            zeroed[first] = np.zeros(2, np.float32)
        obs, _, _, _, infos = env.step(acts)
        robs, *_ = ref.step(zeroed)
        for a, o in obs.items():
            assert np.isfinite(o).all()
            np.testing.assert_array_equal(o, robs[a])
        if step % 3 == 0:
            assert infos[first]["non_finite_action"] is True
        if not env.agents:
            break
    assert env.non_finite_actions == 10
    with pytest.raises(ValueError, match="raise, zero; got 'skip'"):
        copo.ParallelEnv("intersection", non_finite_action="skip")


def test_out_of_range_actions_are_clipped_as_metadrive_does():
    big, unit = short_env(), short_env()
    big.reset(seed=4)
    unit.reset(seed=4)
    for _ in range(20):
        o1, *_ = big.step({a: np.array([5.0, -7.0], np.float32) for a in big.agents})
        o2, *_ = unit.step({a: np.array([1.0, -1.0], np.float32) for a in unit.agents})
        assert o1.keys() == o2.keys()
        for a in o1:
            np.testing.assert_array_equal(o1[a], o2[a])


def test_possible_agents_are_the_episodes_agents():
    env = short_env()
    env.reset(seed=2)
    names = env.possible_agents
    assert names == [f"agent{i}" for i in range(8)]
    rng = np.random.default_rng(2)
    seen, ended = set(env.agents), set()
    while env.agents:
        _, _, term, trunc, _ = env.step(random_actions(env, rng))
        ended |= {a for a in term if term[a] or trunc[a]}
        seen |= set(env.agents)
        assert set(env.agents) <= set(env.possible_agents)
    assert env.possible_agents is names  # one list, updated in place (wrappers keep it)
    assert set(env.possible_agents) == seen == ended and len(seen) > 8
    env.reset(seed=2)
    assert env.possible_agents == [f"agent{i}" for i in range(8)]
