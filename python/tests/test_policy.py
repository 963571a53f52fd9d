"""load_policy: checkpoints of copo train and the CoPO authors' .npz populations."""

import numpy as np
import pytest

import copo
from conftest import PUBLISHED


def obs_of(scenario, seed=0, **settings):
    env = copo.ParallelEnv(scenario, **settings)
    obs, _ = env.reset(seed=seed)
    return env, np.stack([obs[a] for a in env.agents])


def test_npz_ippo():
    p = copo.load_policy(PUBLISHED / "ippo_inter.npz")
    assert p.algorithm == "ipo" and p.obs_dim == 91 and p.scenario is None
    assert not p.takes_lcf and p.lcf_mean is None
    _, obs = obs_of("intersection")
    a = p(obs)
    assert a.shape == (len(obs), 2) and a.dtype == np.float32
    assert ((a >= -1) & (a <= 1)).all()
    np.testing.assert_array_equal(a, p(obs))  # deterministic mean by default
    s = p(obs, stochastic=True)
    assert s.shape == a.shape and not np.array_equal(s, a)
    assert p(obs[0]).shape == (2,)
    with pytest.raises(ValueError, match=r"\(n, 91\)"):
        p(obs[:, :90])
    with pytest.raises(ValueError, match="no LCF"):
        p(obs, lcf=np.zeros(len(obs)))
    copo.load_policy(PUBLISHED / "ippo_inter.npz", env="intersection")
    with pytest.raises(ValueError, match="needs 96.*'bottleneck'"):
        copo.load_policy(PUBLISHED / "ippo_inter.npz", env="bottleneck")


def test_npz_copo_lcf():
    p = copo.load_policy(PUBLISHED / "copo_inter.npz")
    assert p.algorithm == "copo" and p.takes_lcf and p.obs_dim == 91
    _, obs = obs_of("intersection")
    n = len(obs)
    mean = p(obs)
    np.testing.assert_array_equal(mean, p(obs, lcf=np.full(n, p.lcf_mean, np.float32)))
    assert not np.array_equal(p(obs, lcf=np.full(n, -1.0)), p(obs, lcf=np.full(n, 1.0)))
    with pytest.raises(ValueError, match=rf"\({n},\)"):
        p(obs, lcf=np.zeros(n + 1))
    with pytest.raises(ValueError, match=r"\[-1, 1\]"):
        p(obs, lcf=np.full(n, 2.0))
    phi = p.draw_lcf(50)
    assert phi.shape == (50,) and ((phi >= -1) & (phi <= 1)).all()


def test_checkpoint_from_copo_train(trained_dir):
    p = copo.load_policy(trained_dir)
    assert p.algorithm == "ipo" and p.scenario == "bottleneck"
    env = copo.ParallelEnv("bottleneck", num_agents=3)
    assert p.obs_dim == env.obs_dim
    copo.load_policy(trained_dir, env=env)
    ckpts = sorted((trained_dir / "checkpoints").glob("checkpoint_*.pb"))
    assert ckpts
    from_file = copo.load_policy(ckpts[-1])
    _, obs = obs_of("bottleneck", num_agents=3)
    np.testing.assert_array_equal(from_file(obs), p(obs))
    with pytest.raises(ValueError, match="trained on 'bottleneck'"):
        copo.load_policy(trained_dir, env="intersection")
    with pytest.raises(ValueError, match="trained on 'bottleneck'"):
        copo.load_policy(trained_dir, env=copo.VectorEnv("roundabout", 1))
    # Drive the env with it through the dict API.
    env.reset(seed=0)
    for _ in range(20):
        if not env.agents:
            break
        obs_d = {a: o for a, o in env.step(p.act_dict(
            {a: env._env.observations()[k] for k, a in enumerate(env.agents)}))[0].items()}
        assert all(np.isfinite(o).all() for o in obs_d.values())


def test_missing_or_bad_files(tmp_path):
    with pytest.raises(FileNotFoundError):
        copo.load_policy(tmp_path / "nothing_here")
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip")
    with pytest.raises(ValueError):
        copo.load_policy(bad)
    with pytest.raises((ValueError, FileNotFoundError)):
        copo.load_policy(tmp_path)  # a folder without checkpoints


def _openblas():
    """The OpenBLAS this process has loaded (the copo module's), or None."""
    import ctypes
    with open("/proc/self/maps") as maps:
        paths = {line.split()[-1] for line in maps if "libopenblas" in line}
    return ctypes.CDLL(sorted(paths)[0]) if paths else None


def test_actions_do_not_depend_on_blas_threads():
    # copo eval acts with one OpenBLAS thread; so does Policy, whatever the process set
    # (threaded sgemm sums 30 rows in another order), and the process keeps its setting.
    blas = _openblas()
    if blas is None:
        pytest.skip("the module does not use OpenBLAS")
    p = copo.load_policy(PUBLISHED / "copo_inter.npz")
    _, obs = obs_of("intersection")
    obs = np.tile(obs, (8, 1))  # rows enough for OpenBLAS to thread
    blas.openblas_set_num_threads(1)
    one = p(obs)
    blas.openblas_set_num_threads(2)
    np.testing.assert_array_equal(one, p(obs))
    assert blas.openblas_get_num_threads() == 2
