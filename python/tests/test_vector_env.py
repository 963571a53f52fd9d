"""VectorEnv: fixed-shape NumPy arrays, agent slots, auto-reset."""

import threading
import time

import numpy as np
import pytest

import copo


def test_shapes_and_mask():
    v = copo.VectorEnv("intersection", 3, num_agents=12)
    obs, info = v.reset(seed=0)
    assert v.max_agents == 12
    assert obs.shape == (3, 12, v.obs_dim) and obs.dtype == np.float32
    assert info["mask"].shape == (3, 12) and info["mask"].dtype == np.bool_
    assert info["agent_id"].shape == (3, 12) and info["agent_id"].dtype == np.int64
    assert (info["mask"].sum(axis=1) == 12).all()
    rng = np.random.default_rng(0)
    for _ in range(40):
        mask_before, ids_before = info["mask"], info["agent_id"]
        acts = rng.uniform(-1, 1, (3, 12, 2)).astype(np.float32)
        obs, rew, term, trunc, info = v.step(acts)
        for arr in (rew, term, trunc, info["acted"], info["event"], info["mask"]):
            assert arr.shape == (3, 12)
        assert info["final_obs"].shape == obs.shape
        assert np.isfinite(rew).all()
        # The step's outcome is for the agents that were given actions.
        np.testing.assert_array_equal(info["acted"], mask_before)
        assert not (term & trunc).any()
        assert not ((term | trunc) & ~info["acted"]).any()
        # Empty rows are zeros with id -1; an agent keeps its slot until it ends.
        assert (obs[~info["mask"]] == 0).all()
        assert (info["agent_id"][~info["mask"]] == -1).all()
        kept = mask_before & ~(term | trunc) & ~info["env_done"][:, None]
        np.testing.assert_array_equal(info["agent_id"][kept], ids_before[kept])
        for e in range(3):
            live = info["agent_id"][e][info["mask"][e]]
            assert len(set(live.tolist())) == len(live)
        assert ((obs >= 0) & (obs <= 1)).all()


def test_matches_parallel_env():
    # Env 0 of a VectorEnv with seed s runs the same episode as a ParallelEnv with seed s.
    settings = dict(num_agents=8, horizon=30, max_episode_steps=80, dead_vehicle_time_s=0.2)
    v = copo.VectorEnv("intersection", 2, **settings)
    p = copo.ParallelEnv("intersection", **settings)
    vobs, vinfo = v.reset(seed=5)
    pobs, _ = p.reset(seed=5)
    rng = np.random.default_rng(5)
    while p.agents:
        acts = rng.uniform(-1, 1, (2, v.max_agents, 2)).astype(np.float32)
        acts[..., 1] = np.abs(acts[..., 1])  # mostly forward: agents end and respawn
        slot = {f"agent{i}": k for k, i in enumerate(vinfo["agent_id"][0]) if i >= 0}
        assert set(slot) == set(p.agents)
        for a, k in slot.items():
            np.testing.assert_array_equal(vobs[0, k], pobs[a])
        pobs, prew, _, _, _ = p.step({a: acts[0, k] for a, k in slot.items()})
        vobs, vrew, _, _, vinfo = v.step(acts)
        for a, k in slot.items():
            assert vrew[0, k] == np.float32(prew[a])
    assert vinfo["env_done"][0]  # its episode ended in the same step


def test_auto_reset_and_seeds():
    v = copo.VectorEnv("bottleneck", 2, num_agents=4, max_episode_steps=15)
    obs, info = v.reset(seed=1)
    first = obs.copy()
    zeros = np.zeros((2, 4, 2), np.float32)
    for _ in range(14):
        obs, rew, term, trunc, info = v.step(zeros)
        assert not info["env_done"].any()
    obs, rew, term, trunc, info = v.step(zeros)
    assert info["env_done"].all()
    assert (trunc == info["acted"]).all()  # the cap truncates everyone
    assert (info["episode_step"] == 0).all()
    assert info["mask"].sum() == 8
    # The next episodes have new seeds (1 + i + num_envs), so they start elsewhere.
    assert not np.array_equal(obs, first)
    again = copo.VectorEnv("bottleneck", 2, num_agents=4, max_episode_steps=15)
    obs2, _ = again.reset(seed=1)
    np.testing.assert_array_equal(obs2, first)
    obs3, _ = again.reset(seed=3)  # env 0 at seed 3 = env 0's second episode above
    np.testing.assert_array_equal(obs3[0], obs[0])


def test_threads_give_the_same_result():
    outs = []
    for threads in (1, 2):
        v = copo.VectorEnv("intersection", 4, num_threads=threads, num_agents=10)
        obs, _ = v.reset(seed=2)
        rng = np.random.default_rng(2)
        for _ in range(20):
            obs, rew, *_ = v.step(rng.uniform(-1, 1, (4, 10, 2)).astype(np.float32))
        outs.append((obs, rew))
    np.testing.assert_array_equal(outs[0][0], outs[1][0])
    np.testing.assert_array_equal(outs[0][1], outs[1][1])


def test_bad_input():
    v = copo.VectorEnv("intersection", 2, num_agents=5)
    with pytest.raises(ValueError, match="reset"):
        v.step(np.zeros((2, 5, 2), np.float32))
    v.reset()
    with pytest.raises(ValueError, match=r"\(2, 5, 2\)"):
        v.step(np.zeros((2, 5, 3), np.float32))
    with pytest.raises(ValueError, match=r"\(2, 5, 2\)"):
        v.step(np.zeros((10,), np.float32))
    v.step(np.zeros((2, 5, 2)))  # float64 is converted
    with pytest.raises(ValueError, match="num_envs"):
        copo.VectorEnv("intersection", 0)
    with pytest.raises(ValueError, match="valid:"):
        copo.VectorEnv("nowhere", 2)
    with pytest.raises(TypeError, match="unknown setting"):
        copo.VectorEnv("intersection", 2, agents=3)


def test_step_releases_the_gil():
    # While a thread is inside step(), the main thread keeps running Python code.
    v = copo.VectorEnv("intersection", 16, num_agents=20)
    v.reset(seed=0)
    acts = np.zeros((16, 20, 2), np.float32)
    acts[..., 1] = 0.5
    spans = []

    def worker():
        for _ in range(15):
            t0 = time.perf_counter()
            v.step(acts)
            spans.append((t0, time.perf_counter()))

    th = threading.Thread(target=worker)
    ticks = []
    th.start()
    while th.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    th.join()
    inside = sum(1 for t in ticks for a, b in spans if a < t < b)
    assert inside > 0


def run_sync(v, seed, steps, rng_seed):
    obs, info = v.reset(seed=seed)
    rng = np.random.default_rng(rng_seed)
    trace = [obs]
    for _ in range(steps):
        acts = rng.uniform(-1, 1, (v.num_envs, v.max_agents, 2)).astype(np.float32)
        obs, rew, term, trunc, info = v.step(acts)
        trace.append((obs, rew, term, trunc))
    return trace


def test_async_send_recv_matches_sync():
    # EnvPool's loop: async_reset, then recv a batch, send it actions, and again. Each env
    # given the same actions in the same order runs exactly as under step().
    n, bs, steps = 6, 2, 12
    settings = dict(num_agents=6, horizon=30, max_episode_steps=50)
    v = copo.VectorEnv("intersection", n, num_threads=2, batch_size=bs, **settings)
    ref = copo.VectorEnv("intersection", n, **settings)
    assert v.batch_size == bs and v.num_threads == 2
    ref_obs, _ = ref.reset(seed=3)
    rng = np.random.default_rng(1)
    per_env_actions = rng.uniform(-1, 1, (steps, n, 6, 2)).astype(np.float32)
    expected = [[ref_obs[e]] for e in range(n)]
    for t in range(steps):
        obs, *_ = ref.step(per_env_actions[t])
        for e in range(n):
            expected[e].append(obs[e])
    v.async_reset(seed=3)
    got = [[] for _ in range(n)]
    sent = np.zeros(n, int)
    while min(len(g) for g in got) < steps + 1:
        obs, rew, term, trunc, info = v.recv()
        ids = info["env_id"]
        assert obs.shape == (bs, 6, v.obs_dim) and ids.shape == (bs,)
        assert rew.shape == term.shape == info["mask"].shape == (bs, 6)
        for k, e in enumerate(ids):
            if len(got[e]) < steps + 1:
                got[e].append(obs[k])
        # Envs past their share get zeros, so that batch_size envs stay in flight.
        acts = np.zeros((bs, 6, 2), np.float32)
        for k, e in enumerate(ids):
            if sent[e] < steps:
                acts[k] = per_env_actions[sent[e], e]
        v.send(acts, ids)
        sent[ids] += 1
    for e in range(n):
        assert len(got[e]) == steps + 1
        for a, b in zip(got[e], expected[e]):
            np.testing.assert_array_equal(a, b)


def test_recv_of_a_reset_and_bad_async_use():
    v = copo.VectorEnv("bottleneck", 4, batch_size=3, num_agents=4)
    with pytest.raises(ValueError, match="batch_size = 3 envs with results coming, 0 have"):
        v.recv()
    v.async_reset(seed=0)
    obs, rew, term, trunc, info = v.recv()
    assert (rew == 0).all() and not info["acted"].any() and not info["env_done"].any()
    assert (info["mask"].sum(axis=1) == 4).all()
    left = sorted(set(range(4)) - set(info["env_id"].tolist()))
    assert len(left) == 1
    with pytest.raises(ValueError, match=f"env {left[0]} (is still stepping|has a result waiting)"):
        v.send(np.zeros((1, 4, 2), np.float32), left)
    with pytest.raises(ValueError, match=r"\(len\(env_id\), max_agents, 2\) = \(2, 4, 2\)"):
        v.send(np.zeros((3, 4, 2), np.float32), info["env_id"][:2])
    with pytest.raises(ValueError, match="listed twice"):
        v.send(np.zeros((2, 4, 2), np.float32), [0, 0])
    with pytest.raises(ValueError, match=r"env_id 7 is out of range \[0, 4\)"):
        v.send(np.zeros((1, 4, 2), np.float32), [7])
    v.send(np.zeros((3, 4, 2), np.float32), info["env_id"])
    with pytest.raises(ValueError, match="recv\\(\\) it first"):
        v.step(np.zeros((4, 4, 2), np.float32))
    obs, *_ = v.recv()
    assert obs.shape == (3, 4, v.obs_dim)
    with pytest.raises(ValueError, match=r"batch_size must be in \[1, num_envs\] = \[1, 2\]"):
        copo.VectorEnv("bottleneck", 2, batch_size=3)


def test_reset_and_step_a_subset_of_envs():
    settings = dict(num_agents=5, max_episode_steps=40)
    v = copo.VectorEnv("intersection", 4, **settings)
    full, _ = v.reset(seed=10)
    obs, info = v.reset(seed=10, env_id=[2, 0])
    np.testing.assert_array_equal(info["env_id"], [2, 0])
    np.testing.assert_array_equal(obs[0], full[2])
    np.testing.assert_array_equal(obs[1], full[0])
    acts = np.zeros((2, 5, 2), np.float32)
    acts[..., 1] = 1
    obs, rew, term, trunc, info = v.step(acts, env_id=[3, 1])
    assert obs.shape == (2, 5, v.obs_dim)
    np.testing.assert_array_equal(info["episode_step"], [1, 1])
    # Envs 0 and 2 did not move.
    obs_all, _ = copo.VectorEnv("intersection", 4, **settings).reset(seed=10)
    solo = copo.VectorEnv("intersection", 4, **settings)
    solo.reset(seed=10)
    np.testing.assert_array_equal(solo.step(np.tile(acts[:1], (4, 1, 1)))[0][3], obs[0])
    again, info = v.reset(env_id=0)  # seed None: env 0's next episode, base 10 + 0
    assert info["env_id"].tolist() == [0] and v.seeds[0] == 10 + 4
    assert not np.array_equal(again[0], obs_all[0])


def test_per_env_seed_list():
    v = copo.VectorEnv("roundabout", 3, num_agents=6)
    obs, _ = v.reset(seed=[7, 100, 7])
    np.testing.assert_array_equal(v.seeds, [7, 100, 7])
    np.testing.assert_array_equal(obs[0], obs[2])
    p = copo.ParallelEnv("roundabout", num_agents=6)
    pobs, _ = p.reset(seed=100)
    for k, i in enumerate(_slot_ids(v, 1)):
        np.testing.assert_array_equal(obs[1][k], pobs[f"agent{i}"])
    # An int seed s is the list [s, s + 1, ...].
    a, _ = copo.VectorEnv("roundabout", 3, num_agents=6).reset(seed=5)
    b, _ = copo.VectorEnv("roundabout", 3, num_agents=6).reset(seed=[5, 6, 7])
    np.testing.assert_array_equal(a, b)
    with pytest.raises(ValueError, match=r"one int per env reset \(3\)"):
        v.reset(seed=[1, 2])
    with pytest.raises(ValueError, match="seed must be >= 0"):
        v.reset(seed=[1, -2, 3])


def _slot_ids(v, e):
    _, info = v.reset(seed=list(v.seeds))
    return [i for i in info["agent_id"][e] if i >= 0]


def test_render_one_env():
    v = copo.VectorEnv("intersection", 2, render_mode="rgb_array", num_agents=5)
    v.reset(seed=0)
    v.step(np.tile(np.array([0.0, 1.0], np.float32), (2, 5, 1)))
    img = v.render(1)
    assert img.ndim == 3 and img.shape[2] == 3 and img.dtype == np.uint8 and img.std() > 10
    p = copo.ParallelEnv("intersection", num_agents=5)
    p.reset(seed=1)
    p.step({a: np.array([0.0, 1.0], np.float32) for a in p.agents})
    np.testing.assert_array_equal(img, p.render())  # env 1 runs seed 0 + 1
    with pytest.raises(ValueError, match="render_mode='rgb_array'"):
        copo.VectorEnv("intersection", 1).render(0)
    with pytest.raises(ValueError, match="out of range"):
        v.render(2)


def test_workers_step_while_python_holds_the_gil():
    # send() returns at once; a worker thread steps the envs while this thread runs pure
    # Python (x counts its work while results are still coming), and the results are all
    # there before recv() is called (num_ready only looks). 32 env steps of 40 agents on one
    # worker take tens of milliseconds, send() microseconds.
    v = copo.VectorEnv("roundabout", 32, num_threads=1, num_agents=40)
    v.reset(seed=0)
    acts = np.zeros((32, 40, 2), np.float32)
    acts[..., 1] = 0.5
    v.send(acts)
    x, deadline = 0, time.perf_counter() + 60
    while v.num_ready < 32 and time.perf_counter() < deadline:
        for _ in range(1000):  # Python work
            x += 1
    assert v.num_ready == 32, "the envs did not step while Python ran"
    assert x > 0, "send() returned only when every env had stepped"
    obs, *_, info = v.recv()
    ref = copo.VectorEnv("roundabout", 32, num_agents=40)
    ref.reset(seed=0)
    order = np.argsort(info["env_id"])  # recv() gives them in the order they finished
    np.testing.assert_array_equal(obs[order], ref.step(acts)[0])
    assert v.num_ready == 0


def test_options_and_close():
    import gc
    import os
    threads = lambda: len(os.listdir("/proc/self/task"))  # noqa: E731
    gc.collect()  # earlier tests' envs, with their threads, go first
    before = threads()
    v = copo.VectorEnv("intersection", 3, num_threads=2, num_agents=3)
    assert threads() == before + 2  # the worker threads
    v.reset(seed=0, options={"anything": 1})
    with pytest.raises(ValueError, match="'horizon' is a setting"):
        v.reset(options={"horizon": 10})
    v.close()
    assert threads() == before  # close() stopped them
    with pytest.raises(ValueError, match="closed"):
        v.reset()


def test_non_finite_actions_in_a_vector_env():
    v = copo.VectorEnv("intersection", 2, num_agents=4)
    _, info = v.reset(seed=0)
    acts = np.zeros((2, 4, 2), np.float32)
    acts[1, 2, 0] = np.nan
    agent = info["agent_id"][1, 2]
    with pytest.raises(ValueError, match=rf"agent{agent} \(env 1, slot 2\) is not finite"):
        v.step(acts)
    z = copo.VectorEnv("intersection", 2, non_finite_action="zero", num_agents=4)
    ref = copo.VectorEnv("intersection", 2, num_agents=4)
    z.reset(seed=0)
    ref.reset(seed=0)
    obs, *_ = z.step(acts)
    np.testing.assert_array_equal(obs, ref.step(np.zeros((2, 4, 2), np.float32))[0])
    assert z.non_finite_actions == 1 and np.isfinite(obs).all()
    # A NaN in a row without an agent is ignored, as every action there is.
    one = copo.VectorEnv("intersection", 1, num_agents=6, respawn=False)
    _, info = one.reset(seed=0)
    rng = np.random.default_rng(0)
    for _ in range(300):
        if not info["mask"].all():
            break
        acts = rng.uniform(-1, 1, (1, 6, 2)).astype(np.float32)
        acts[..., 1] = 1  # full throttle: some car leaves the road or crashes
        *_, info = one.step(acts)
    empty = np.flatnonzero(~info["mask"][0])
    assert len(empty), "no slot was ever empty"
    acts = np.zeros((1, 6, 2), np.float32)
    acts[0, empty] = np.nan
    one.step(acts)
