"""Times copo.VectorEnv driven by a learned policy: the synchronous step() loop beside the
EnvPool-style asynchronous loop (recv / send with batch_size < num_envs), in one run.

    PYTHONPATH=build/python /usr/bin/python3 examples/bench_vector_env.py

Synchronous: the policy acts on every env's observations, then step() waits for every env.
Asynchronous: recv() returns the first batch_size envs to finish; while the policy acts on
them, the worker threads step the envs that were sent before. Both count agent steps (one
live agent's action) per second of wall time over the same number of env steps, and the
process's CPU time (user + system) per 1000 env steps: the work each loop costs. The
reference figure (NumPy float32 matrix products, GFLOP/s) is measured in the same run, so
that runs on other machines, or beside other work, can be set side by side.
"""

import argparse
import os
import pathlib
import resource
import time

# One OpenBLAS thread for the policy: in the asynchronous loop the env worker threads use the
# other cores while it runs, and spinning BLAS threads would take them (set it to compare).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import copo  # noqa: E402

REPO = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_POLICY = REPO / "tests" / "data" / "published" / "ippo_inter.npz"


def reference_gflops(seconds=0.5):
    a = np.random.default_rng(0).standard_normal((256, 256)).astype(np.float32)
    b = np.random.default_rng(1).standard_normal((256, 512)).astype(np.float32)
    n, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        a @ b
        n += 1
    return n * 2 * 256 * 256 * 512 / (time.perf_counter() - t0) / 1e9


def cpu_seconds():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def act(policy, obs, mask):
    actions = np.zeros(obs.shape[:2] + (2,), np.float32)
    actions[mask] = policy(obs[mask])
    return actions


def run_sync(args, policy):
    venv = copo.VectorEnv(args.env, args.num_envs, num_threads=args.threads,
                          num_agents=args.agents)
    obs, info = venv.reset(seed=args.seed)
    agent_steps, env_steps = 0, 0
    t0 = time.perf_counter()
    while env_steps < args.env_steps:
        actions = act(policy, obs, info["mask"])
        agent_steps += int(info["mask"].sum())
        obs, _, _, _, info = venv.step(actions)
        env_steps += venv.num_envs
    return agent_steps, env_steps, time.perf_counter() - t0, venv


def split_costs(args, policy, env_steps=800):
    """CPU seconds per env step of the policy (act) and of the envs (step) on one thread."""
    venv = copo.VectorEnv(args.env, args.num_envs, num_threads=1, num_agents=args.agents)
    obs, info = venv.reset(seed=args.seed)
    t_act = t_step = 0.0
    for _ in range(max(1, env_steps // venv.num_envs)):
        t0 = time.process_time()
        actions = act(policy, obs, info["mask"])
        t1 = time.process_time()
        obs, _, _, _, info = venv.step(actions)
        t_act += t1 - t0
        t_step += time.process_time() - t1
    n = max(1, env_steps // venv.num_envs) * venv.num_envs
    return t_act / n, t_step / n


def run_async(args, policy):
    venv = copo.VectorEnv(args.env, args.num_envs, num_threads=args.threads,
                          batch_size=args.batch_size, num_agents=args.agents)
    venv.async_reset(seed=args.seed)
    agent_steps, env_steps = 0, 0
    t0 = time.perf_counter()
    while env_steps < args.env_steps:
        obs, _, _, _, info = venv.recv()
        actions = act(policy, obs, info["mask"])
        agent_steps += int(info["mask"].sum())
        venv.send(actions, info["env_id"])
        env_steps += len(info["env_id"])
    venv.recv()  # the last batch sent
    return agent_steps, env_steps, time.perf_counter() - t0, venv


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--env", default="intersection", choices=copo.SCENARIOS)
    ap.add_argument("--num-envs", type=int, default=8)
    ap.add_argument("--batch-size", type=int, default=0, help="async batch; 0: num_envs / 2")
    ap.add_argument("--threads", type=int, default=2, help="VectorEnv worker threads")
    ap.add_argument("--env-steps", type=int, default=2000,
                    help="env steps timed per mode and round")
    ap.add_argument("--agents", type=int, default=0, help="0: the scenario's default")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--rounds", type=int, default=10, help="paired sync / async rounds")
    ap.add_argument("--policy", default=str(DEFAULT_POLICY),
                    help="a .npz or results folder that fits --env (default: the CoPO "
                         "authors' IPPO Intersection population)")
    args = ap.parse_args()
    args.batch_size = args.batch_size or max(1, args.num_envs // 2)
    policy = copo.load_policy(args.policy, env=args.env)

    gflops = reference_gflops()
    p_cost, e_cost = split_costs(args, policy)
    rates = {"sync": [], "async": []}
    ratios = []
    for r in range(args.rounds):
        # Paired rounds, in alternating order: a change in the machine's other load hits
        # both modes alike.
        order = (("sync", run_sync), ("async", run_async))
        got = {}
        for mode, run in (order if r % 2 == 0 else order[::-1]):
            cpu0 = cpu_seconds()
            agent_steps, env_steps, dt, venv = run(args, policy)
            cpu = cpu_seconds() - cpu0
            got[mode] = (agent_steps / dt, env_steps / dt, agent_steps / env_steps,
                         1000 * cpu / env_steps)
            rates[mode].append(got[mode])
        ratios.append(got["async"][0] / got["sync"][0])
    print(f"copo.VectorEnv {args.env}: {venv.num_envs} envs x {venv.max_agents} agents, "
          f"{args.threads} worker threads, policy {os.path.basename(args.policy)} "
          f"({policy.algorithm}), {args.env_steps} env steps per mode and round, "
          f"{args.rounds} rounds (medians)")
    for mode in ("sync", "async"):
        rate = float(np.median([x[0] for x in rates[mode]]))
        env_rate = float(np.median([x[1] for x in rates[mode]]))
        live = float(np.mean([x[2] for x in rates[mode]]))
        cpu = float(np.median([x[3] for x in rates[mode]]))
        label = ("step()" if mode == "sync" else
                 f"recv/send, batch_size {args.batch_size}")
        print(f"  {mode:5s} {label:26s} agent steps/s {rate:9.0f}   env steps/s "
              f"{env_rate:7.0f}   CPU s / 1000 env steps {cpu:.3f}   "
              f"(mean {live:.1f} live agents)")
    print(f"  async / sync: {np.median(ratios):.2f}x agent steps/s (rounds: "
          f"{', '.join(f'{x:.2f}' for x in ratios)})")
    # Two free cores: sync takes P + E / 2 per env step, async at best (P + E) / 2.
    print(f"  per env step on one thread: policy (act) {1e3 * p_cost:.3f} ms CPU, envs (step) "
          f"{1e3 * e_cost:.3f} ms CPU; async / sync can reach "
          f"{(2 * p_cost + e_cost) / (p_cost + e_cost):.2f}x on 2 free cores")
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"  reference: NumPy float32 256x256 by 256x512 products {gflops:.1f} GFLOP/s; "
          f"{os.cpu_count()} CPUs, load average {load:.2f}")


if __name__ == "__main__":
    main()
