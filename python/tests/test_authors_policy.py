"""copo's policies act as the CoPO authors' own evaluation code does.

Their copo_code/copo/eval/get_policy_function.py (CoPO commit 86975e9, vendored unmodified
with its Apache-2.0 licence under tests/third_party/copo-86975e9/) runs here on every
published population and on copo's exports, on real observations, and is compared with
copo.load_policy.
"""

import importlib.util
import subprocess

import numpy as np
import pytest

import copo
from conftest import PUBLISHED, THIRD_PARTY, copo_bin

SCENARIO_OF = {"inter": "intersection", "round": "roundabout", "bottle": "bottleneck",
               "tollgate": "tollgate", "parking": "parkinglot"}
FILES = sorted(p.name for p in PUBLISHED.glob("*.npz"))


def authors_module():
    spec = importlib.util.spec_from_file_location(
        "get_policy_function", THIRD_PARTY / "copo-86975e9" / "get_policy_function.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def observations(scenario, steps=30, **settings):
    """{agent: obs} of every step of a short random run: varied, real observations."""
    env = copo.ParallelEnv(scenario, **settings)
    obs, _ = env.reset(seed=0)
    rng = np.random.default_rng(0)
    seen = []
    for _ in range(steps):
        seen.append(obs)
        if not env.agents:
            break
        obs, *_ = env.step({a: rng.uniform(-1, 1, 2).astype(np.float32) for a in env.agents})
    return seen


def authors_means(mod, model, obs_dict):
    """The authors' PolicyFunction with the LCF at its mean, made deterministic: their own
    process_svo appends the LCF, their _compute_actions_for_tf_policy gives the Gaussian's
    mean."""
    f = mod.PolicyFunction(model_name=model, use_distributional_svo=False,
                           checkpoint_dir_name=str(PUBLISHED))
    agents = list(obs_dict)
    full = f.process_svo(obs_dict)
    x = np.stack([full[a] for a in agents])
    w = mod._checkpoints_buffers[model]
    suffix = "_1" if model.startswith("copo") else ""
    return mod._compute_actions_for_tf_policy(w, x, deterministic=True, policy_name="default",
                                             layer_name_suffix=suffix)


def test_every_published_file_is_here():
    assert len(FILES) == 10
    assert {f.split("_")[0] for f in FILES} == {"copo", "ippo"}


@pytest.mark.parametrize("name", FILES)
def test_published_file_acts_as_the_authors_code(name):
    mod = authors_module()
    model = name[:-4]
    scenario = SCENARIO_OF[model.split("_")[1]]
    policy = copo.load_policy(PUBLISHED / name, env=scenario)
    if model.startswith("copo"):
        # The LCF mean their code uses for this file, not 0.
        assert policy.lcf_mean == pytest.approx(mod.meta_svo_lookup_table[model][0], abs=1e-12)
    worst = 0.0
    for obs_dict in observations(scenario):
        theirs = authors_means(mod, model, obs_dict)
        obs = np.stack(list(obs_dict.values()))
        raw = policy(obs, clip=False)
        worst = max(worst, float(np.abs(raw - theirs).max()))
        # copo's default clips to the action range the env clips to anyway.
        np.testing.assert_allclose(policy(obs), np.clip(theirs, -1, 1), atol=1e-5)
    assert worst < 1e-5, worst


@pytest.mark.parametrize("name", ["copo_inter.npz", "ippo_round.npz"])
def test_stochastic_actions_follow_the_authors_gaussian(name):
    # Their PolicyFunction samples N(mean, exp(log_std)) unclipped; so does copo with
    # stochastic=True, clip=False: the same mean and spread over many draws of one row.
    mod = authors_module()
    model = name[:-4]
    scenario = SCENARIO_OF[model.split("_")[1]]
    obs_dict = observations(scenario, steps=5)[-1]
    first = next(iter(obs_dict))
    one = {f"agent{i}": obs_dict[first] for i in range(4000)}
    np.random.seed(0)
    f = mod.PolicyFunction(model_name=model, use_distributional_svo=False,
                           checkpoint_dir_name=str(PUBLISHED))
    theirs = np.stack(list(f(one, {}).values()))
    policy = copo.load_policy(PUBLISHED / name, seed=1)
    ours = policy(np.stack(list(one.values())), stochastic=True, clip=False)
    assert np.abs(ours).max() > 0  # nothing clipped to zero
    np.testing.assert_allclose(ours.mean(0), theirs.mean(0), atol=0.02)
    np.testing.assert_allclose(ours.std(0), theirs.std(0), rtol=0.08)


def export(results_dir, out):
    r = subprocess.run([str(copo_bin()), "export", "--checkpoint", str(results_dir), "--npz",
                        str(out)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr


def test_ipo_export_acts_as_the_authors_code(trained_dir, tmp_path):
    # Named as the authors name an IPPO file, so that their PolicyFunction takes it.
    path = tmp_path / "ippo_export.npz"
    export(trained_dir, path)
    mod = authors_module()
    policy = copo.load_policy(path, env="bottleneck")
    for obs_dict in observations("bottleneck", num_agents=3):
        f = mod.PolicyFunction(model_name="ippo_export", checkpoint_dir_name=str(tmp_path))
        w = mod._checkpoints_buffers["ippo_export"]
        x = np.stack(list(obs_dict.values()))
        theirs = mod._compute_actions_for_tf_policy(w, x, deterministic=True,
                                                    policy_name="default")
        np.testing.assert_allclose(policy(x, clip=False), theirs, atol=1e-5)
        assert f.model_name == "ippo_export"
    # And the export drives as its checkpoint does.
    x = np.stack(list(observations("bottleneck", num_agents=3)[-1].values()))
    np.testing.assert_array_equal(policy(x), copo.load_policy(trained_dir)(x))


def test_copo_export_acts_as_the_authors_network(trained_copo_dir, tmp_path):
    # Their table knows only their own files, so the LCF the export carries
    # (copo/lcf_mean) goes in as their process_svo would put it: (phi + 1) / 2 appended.
    path = tmp_path / "copo_export.npz"
    export(trained_copo_dir, path)
    mod = authors_module()
    w = dict(np.load(path))
    phi = float(w["copo/lcf_mean"])
    policy = copo.load_policy(path, env="bottleneck")
    assert policy.lcf_mean == pytest.approx(phi, abs=1e-7)
    ckpt = copo.load_policy(trained_copo_dir)
    for obs_dict in observations("bottleneck", num_agents=3):
        x = np.stack(list(obs_dict.values()))
        with_lcf = np.concatenate([x, np.full((len(x), 1), (phi + 1) / 2)], axis=1)
        theirs = mod._compute_actions_for_tf_policy(w, with_lcf, deterministic=True,
                                                    policy_name="default",
                                                    layer_name_suffix="_1")
        np.testing.assert_allclose(policy(x, clip=False), theirs, atol=1e-5)
        # The checkpoint acts the same at its distribution's centre.
        np.testing.assert_allclose(ckpt(x, clip=False), policy(x, clip=False), atol=1e-6)


def test_clip_option_and_lcf_override():
    policy = copo.load_policy(PUBLISHED / "copo_inter.npz", clip=False)
    x = np.stack(list(observations("intersection", steps=3)[-1].values()))
    raw = policy(x)
    assert raw.max() > 1 or raw.min() < -1, "no mean outside [-1, 1] to show the difference"
    np.testing.assert_array_equal(policy(x, clip=True), np.clip(raw, -1, 1))
    at_zero = copo.load_policy(PUBLISHED / "copo_inter.npz", lcf_mean=0.0)
    assert at_zero.lcf_mean == 0.0
    np.testing.assert_array_equal(at_zero(x), policy(x, lcf=np.zeros(len(x)), clip=True))
    assert not np.array_equal(at_zero(x), policy(x, clip=True))
    with pytest.raises(ValueError, match="CoPO populations only"):
        copo.load_policy(PUBLISHED / "ippo_inter.npz", lcf_mean=0.3)
    # draw_lcf draws from the authors' N(mean, std) for their file.
    phi = copo.load_policy(PUBLISHED / "copo_inter.npz", seed=3).draw_lcf(20000)
    assert phi.mean() == pytest.approx(0.36825, abs=0.003)
    assert phi.std() == pytest.approx(0.08807, rel=0.05)
