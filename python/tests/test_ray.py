"""The Ray example on a local cluster of 2 workers: rollouts come back, and equal the same
rollouts run in this process (seeded actors give the same bits wherever they run)."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ray = pytest.importorskip("ray")
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
import ray_rollouts  # noqa: E402

# Run as a script the example's actor travels by value (it lives in __main__); imported here it
# would travel by reference to a module the workers cannot import.
ray.cloudpickle.register_pickle_by_value(ray_rollouts)


EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "ray_rollouts.py"


def test_the_example_script_collects_from_two_actors_on_its_own_local_cluster():
    # First in the file: it starts (and stops) its own cluster before the fixture's.
    run = subprocess.run([sys.executable, str(EXAMPLE), "--workers", "2", "--envs-per-worker", "1", "--steps", "5"], capture_output=True, text=True, timeout=240, env=os.environ)
    assert run.returncode == 0, run.stderr[-2000:]
    assert "2 actors x 1 envs x 5 steps: 10 transitions" in run.stdout


@pytest.fixture(scope="module")
def local_cluster():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


def test_two_ray_actors_return_the_rollouts_this_process_would_compute(local_cluster):
    rollouts = ray_rollouts.collect(workers=2, envs_per_worker=2, steps=15, task="toss", seed=4)
    assert len(rollouts) == 2
    for index, got in enumerate(rollouts):
        assert got["rewards"].shape == (15, 2) and got["volumes"].shape == (15, 2, 5)
        expected = ray_rollouts.run_rollout("toss", ray_rollouts.worker_seeds(4, index, 2), 15, policy_seed=4 + 1_000_003 * (index + 1))
        for key in expected:
            assert np.array_equal(got[key], expected[key]), key
    # The two actors ran different environments.
    assert not np.array_equal(rollouts[0]["actions"], rollouts[1]["actions"])
