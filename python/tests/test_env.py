import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import chahan
from chahan.envs.pan_env import ActionError, PanEnv


def rollout(env, seed, steps=40):
    rng = np.random.default_rng(123)
    obs, _ = env.reset(seed=seed)
    trace = [obs["heights"].copy()]
    rewards = []
    for _ in range(steps):
        obs, reward, terminated, truncated, _ = env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
        trace.append(obs["heights"].copy())
        rewards.append(reward)
        if terminated or truncated:
            break
    return np.array(trace), np.array(rewards)


@pytest.mark.parametrize("kwargs", [{"task": "serve"}, {"task": "toss"}, {"task": "mix"}, {"task": "serve", "tool": "spatula"}])
def test_pan_env_passes_gymnasiums_env_checker(kwargs):
    env = gym.make("chahan/Pan-v0", **kwargs)
    check_env(env.unwrapped, skip_render_check=True)
    env.close()


def test_same_seed_gives_the_same_trajectory_bit_for_bit():
    a, b = PanEnv(task="toss"), PanEnv(task="toss")
    ha, ra = rollout(a, seed=7)
    hb, rb = rollout(b, seed=7)
    assert np.array_equal(ha, hb) and np.array_equal(ra, rb)
    # And the same environment reset to the same seed again.
    hc, rc = rollout(a, seed=7)
    assert np.array_equal(ha, hc) and np.array_equal(ra, rc)
    hd, _ = rollout(a, seed=8)
    assert not np.array_equal(ha[0], hd[0])


def test_tipping_over_the_plate_serves_and_is_rewarded():
    env = PanEnv(task="serve")
    env.reset(seed=1)
    total = 0.0
    # Over to the plate (x 0.25 m) and up, then tip towards it.
    for k in range(150):
        action = np.zeros(4, np.float32)
        if k < 10:
            action[3], action[2] = 0.5, 0.2
        elif k < 40:
            action[0] = 0.6
        obs, reward, terminated, _, info = env.step(action)
        total += reward
        if terminated:
            break
    assert info["served_share"] > 0.3
    assert total == pytest.approx(info["served_share"] - info["lost_share"], abs=1e-9)


def test_resting_pan_earns_nothing_in_either_task():
    for task in ("serve", "toss"):
        env = PanEnv(task=task)
        env.reset(seed=0)
        _, reward, terminated, truncated, _ = env.step(np.zeros(4, np.float32))
        assert reward == 0.0 and not terminated and not truncated


@pytest.mark.parametrize(
    "action, message",
    [
        (np.zeros(3, np.float32), "shape (4,)"),
        (np.array([0, 0, np.nan, 0], np.float32), "action[2] is nan"),
        (np.array([0, 1.5, 0, 0], np.float32), "action[1] = 1.5 is outside"),
        (np.array(["a", "b", "c", "d"]), "dtype <U1"),
        (np.zeros(4, np.complex64), "dtype complex64"),
    ],
)
def test_bad_actions_name_the_problem_and_step_nothing(action, message):
    env = PanEnv()
    env.reset(seed=2)
    env.step(np.array([0.2, 0, 0, 0], np.float32))
    before = env.simulation.heights.copy(), env.simulation.time_s
    with pytest.raises(ActionError) as error:
        env.step(action)
    assert message in str(error.value)
    assert np.array_equal(env.simulation.heights, before[0]) and env.simulation.time_s == before[1]


def test_a_closed_environment_refuses_to_step_or_reset():
    env = PanEnv()
    env.reset(seed=0)
    env.close()
    with pytest.raises(chahan.ClosedError, match="closed"):
        env.step(np.zeros(4, np.float32))
    with pytest.raises(chahan.ClosedError, match="closed"):
        env.reset(seed=0)


def test_unknown_tasks_say_which_exist_and_why_heat_is_missing():
    with pytest.raises(ValueError, match="mix, serve, toss.*heat"):
        PanEnv(task="heat")


def test_shaking_the_pan_mixes_the_egg_and_the_rewards_sum_to_the_mixing():
    env = PanEnv(task="mix")
    obs, info = env.reset(seed=3)
    start = info["lacey_egg"]
    # The egg lies on the near half: its share is there, not on the far half.
    xz = env.lattice_xz
    near, far = obs["egg_share"][xz[:, 0] < -0.03], obs["egg_share"][xz[:, 0] > 0.03]
    assert near.mean() > 0.05 and far.max() == 0.0
    total = 0.0
    for k in range(60):
        # To and fro along x at about 3 Hz (the toss's translation), level.
        action = np.array([0, 0, 0, 1.0 if (k // 2) % 2 == 0 else -1.0], np.float32)
        obs, reward, terminated, _, info = env.step(action)
        total += reward
        assert not terminated
    assert info["lacey_egg"] > start + 0.05, (start, info["lacey_egg"])
    assert total == pytest.approx(info["lacey_egg"] - start - 10 * info["lost_share"], abs=1e-9)
    sim = env.simulation
    assert sim.ingredient_volume("egg", "all") == pytest.approx(4e-5, rel=1e-9)


def test_bad_ingredients_are_refused_by_name():
    sim = chahan.Simulation()
    with pytest.raises(chahan.ChahanError, match="unknown ingredient 'bacon'"):
        sim.lay_ingredient("bacon", 1e-5, (0, 0), 0.03)
    with pytest.raises(chahan.ChahanError, match="volume"):
        sim.lay_ingredient("egg", -1.0, (0, 0), 0.03)
    with pytest.raises(chahan.ChahanError, match="centre"):
        sim.add_ingredient("egg", 1e-5, (1.0, 0), 0.03)
    assert sim.ingredient_field("egg") is None and sim.field_count == 0
    sim.add_ingredient("scallion", 1e-5, (0, 0), 0.03)
    assert sim.ingredient_field("scallion") == 0


def test_vectorised_environments_step_like_single_ones():
    single = PanEnv(task="toss")
    expected, _ = rollout(single, seed=11, steps=10)
    vector = gym.make_vec("chahan/Pan-v0", num_envs=2, vectorization_mode="sync", task="toss")
    obs, _ = vector.reset(seed=[11, 12])
    rng = np.random.default_rng(123)
    heights = [obs["heights"][0].copy()]
    for _ in range(10):
        a = rng.uniform(-1, 1, (4,)).astype(np.float32)
        obs, *_ = vector.step(np.stack([a, a]))
        heights.append(obs["heights"][0].copy())
    vector.close()
    assert np.array_equal(np.array(heights), expected)
