"""Rollouts of chahan/Pan-v0 from N Ray actors, each holding a vector of environments.

On this machine (Ray starts a local cluster):

    python examples/ray_rollouts.py --workers 2 --envs-per-worker 4 --steps 300

On a multi-machine Ray cluster (`ray start --head` on one machine, `ray start
--address=HEAD:6379` on the others, the package installed on every one of them):

    python examples/ray_rollouts.py --address auto --workers 32 --envs-per-worker 8

Ray places the actors on the cluster's machines; nothing in the script changes. Each actor
seeds its environments and its policy from (seed, worker index), so a run gives the same
rollouts whichever machine each actor lands on.
"""

from __future__ import annotations

import argparse
import time
from typing import Dict, List, Optional

import numpy as np


def run_rollout(task: str, seeds: List[int], steps: int, policy_seed: int) -> Dict[str, np.ndarray]:
    """Steps len(seeds) environments (Gymnasium's sync vector) for ``steps`` control steps
    with a seeded random policy; the arrays are (steps, envs[, …])."""
    import gymnasium as gym

    import chahan  # noqa: F401  (registers chahan/Pan-v0)

    envs = gym.make_vec("chahan/Pan-v0", num_envs=len(seeds), vectorization_mode="sync", task=task)
    try:
        rng = np.random.default_rng(policy_seed)
        obs, _ = envs.reset(seed=seeds)
        shape = (steps, len(seeds))
        out = {
            "actions": np.zeros(shape + envs.single_action_space.shape, np.float32),
            "rewards": np.zeros(shape),
            "terminated": np.zeros(shape, bool),
            "truncated": np.zeros(shape, bool),
            "volumes": np.zeros(shape + (5,), np.float32),
        }
        for k in range(steps):
            action = rng.uniform(-1.0, 1.0, (len(seeds),) + envs.single_action_space.shape).astype(np.float32)
            obs, reward, terminated, truncated, _ = envs.step(action)
            out["actions"][k], out["rewards"][k] = action, reward
            out["terminated"][k], out["truncated"][k] = terminated, truncated
            out["volumes"][k] = obs["volumes"]
        return out
    finally:
        envs.close()


def worker_seeds(seed: int, worker: int, envs_per_worker: int) -> List[int]:
    return [seed + worker * envs_per_worker + i for i in range(envs_per_worker)]


def collect(workers: int, envs_per_worker: int, steps: int, task: str = "toss", seed: int = 0) -> List[Dict[str, np.ndarray]]:
    """One rollout from each of ``workers`` Ray actors (ray.init must have been called)."""
    import ray

    @ray.remote(num_cpus=1)
    class RolloutWorker:
        def __init__(self, index: int):
            self.index = index

        def rollout(self) -> Dict[str, np.ndarray]:
            return run_rollout(task, worker_seeds(seed, self.index, envs_per_worker), steps, policy_seed=seed + 1_000_003 * (self.index + 1))

    actors = [RolloutWorker.remote(i) for i in range(workers)]
    try:
        return ray.get([a.rollout.remote() for a in actors])
    finally:
        for a in actors:
            ray.kill(a)


def main(argv: Optional[List[str]] = None) -> None:
    import ray

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--address", default=None, help="a Ray cluster's address ('auto' for the one this machine joined); default: a local cluster")
    parser.add_argument("--workers", type=int, default=2, help="Ray actors, one CPU each")
    parser.add_argument("--envs-per-worker", type=int, default=4)
    parser.add_argument("--steps", type=int, default=300, help="control steps per environment (30 Hz: 300 = 10 s)")
    parser.add_argument("--task", default="toss", help="serve or toss")
    parser.add_argument("--seed", type=int, default=0)
    a = parser.parse_args(argv)
    if a.address:
        ray.init(address=a.address)
    else:
        ray.init(num_cpus=a.workers, include_dashboard=False)
    start = time.perf_counter()
    rollouts = collect(a.workers, a.envs_per_worker, a.steps, a.task, a.seed)
    wall_s = time.perf_counter() - start
    transitions = sum(r["rewards"].size for r in rollouts)
    mean_return = float(np.mean([r["rewards"].sum(axis=0).mean() for r in rollouts]))
    print(f"{a.workers} actors x {a.envs_per_worker} envs x {a.steps} steps: {transitions} transitions in {wall_s:.1f} s ({transitions / wall_s:.0f}/s incl. start-up), mean return {mean_return:.4f}")
    ray.shutdown()


if __name__ == "__main__":
    main()
