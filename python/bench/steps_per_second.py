"""Steps per second of chahan/Pan-v0: one environment, and Gymnasium's sync and async vectors.

    python bench/steps_per_second.py [--seconds 5] [--json]

An environment step is one control step (1/30 s) of 4 model steps (1/120 s each) under a
seeded random policy (task toss, ring:10 lattice, 331 points), episodes reset when they end.
The model's own step rate through the binding (no environment) is measured alongside.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import time

import gymnasium as gym
import numpy as np

import chahan


def model_steps_per_second(seconds: float) -> float:
    sim = chahan.Simulation()
    sim.heap_mound(0.09)
    k, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        k += 1
        angle = 0.4 * math.sin(k / 40)  # a slow rocking, so the rice slides every step
        sim.step(1 / 120, (0.0, 0.15, 0.0), (0.0, 0.0, math.sin(-0.5 * angle), math.cos(-0.5 * angle)))
    return k / (time.perf_counter() - start)


def env_steps_per_second(envs, num_envs: int, seconds: float) -> float:
    rng = np.random.default_rng(0)
    envs.reset(seed=list(range(num_envs)) if num_envs > 1 else 0)
    shape = envs.action_space.shape
    k, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        _, _, terminated, truncated, _ = envs.step(rng.uniform(-1, 1, shape).astype(np.float32))
        k += 1
        if num_envs == 1 and (terminated or truncated):
            envs.reset()
    return k * num_envs / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seconds", type=float, default=5.0, help="wall time per measurement, s")
    parser.add_argument("--json", action="store_true")
    a = parser.parse_args()
    rows = {"model steps/s (Simulation.step, no env)": model_steps_per_second(a.seconds)}
    single = gym.make("chahan/Pan-v0", task="toss")
    rows["env steps/s, 1 env"] = env_steps_per_second(single, 1, a.seconds)
    single.close()
    for mode, n in (("sync", 2), ("sync", 4), ("async", 2), ("async", 4)):
        envs = gym.make_vec("chahan/Pan-v0", num_envs=n, vectorization_mode=mode, task="toss")
        rows[f"env steps/s, {mode} vector of {n}"] = env_steps_per_second(envs, n, a.seconds)
        envs.close()
    machine = f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    if a.json:
        print(json.dumps({"machine": machine, **rows}))
        return
    print(machine)
    for name, value in rows.items():
        print(f"  {name:<42} {value:10.0f}")


if __name__ == "__main__":
    main()
