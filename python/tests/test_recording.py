import json
import math
import subprocess

import numpy as np
import pytest

import chahan
from conftest import RECORDINGS

SHIPPED = sorted(RECORDINGS.glob("*.jsonl"))
VOLUME_KEYS = ["volume_initial_m3", "volume_pan_m3", "volume_air_m3", "volume_plate_m3", "volume_counter_m3", "volume_tool_m3"]


def cli_replay(cli, path):
    out = subprocess.run([str(cli), "replay", str(path), "--json"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def test_every_shipped_recording_is_shipped():
    assert len(SHIPPED) >= 7


@pytest.mark.parametrize("path", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_replay_from_python_ends_in_the_clis_bits(chahan_cli, path):
    expected = cli_replay(chahan_cli, path)
    sim = chahan.replay(path)
    v = sim.volumes
    got = [v.initial_m3, v.pan_m3, v.air_m3, v.plate_m3, v.counter_m3, v.tool_m3]
    # Exact: the JSON numbers are Rust's shortest round-trip form of the doubles.
    assert got == [expected[k] for k in VOLUME_KEYS]
    assert sim.time_s == expected["duration_s"]


def test_a_recording_made_in_python_replays_to_the_same_bits_in_the_cli(chahan_cli, tmp_path):
    sim = chahan.Simulation(seed=3, volume_m3=0.001, repose_angle_deg=38.0)
    sim.start_recording(hz=120.0, description="python: tilt and shake over the plate")
    for k in range(1, 481):
        t = k / 120
        angle = min(t / 3.0, 1.0) * math.radians(110)
        reach = min(t / 1.5, 1.0)
        x = reach * 0.2 + 0.01 * math.sin(2 * math.pi * 3 * t)
        sim.step(1 / 120, (x, 0.15 + 0.07 * reach, 0.0), (0.0, 0.0, math.sin(-0.5 * angle), math.cos(-0.5 * angle)))
    recording = sim.stop_recording()
    path = tmp_path / "python.jsonl"
    recording.save(path)
    expected = cli_replay(chahan_cli, path)
    v = sim.volumes
    assert [v.initial_m3, v.pan_m3, v.air_m3, v.plate_m3, v.counter_m3, v.tool_m3] == [expected[k] for k in VOLUME_KEYS]
    assert v.plate_m3 > 0.0
    # And back through Python: the same heights, bit for bit.
    again = chahan.replay(chahan.Recording.load(path))
    assert np.array_equal(again.heights, sim.heights)
    assert np.array_equal(again.body_heights("plate"), sim.body_heights("plate"))


def test_a_tool_recording_made_in_python_replays_to_the_same_bits(tmp_path):
    sim = chahan.Simulation()
    upright = (0.0, 0.0, math.sin(-math.pi / 4), math.cos(-math.pi / 4))
    sim.start_recording(tool="spatula", tool_position_m=(-0.1, 0.1, 0.0), tool_orientation=upright)
    for k in range(1, 241):
        sim.set_tool_pose((-0.1 + 0.2 * k / 240, 0.1, 0.0), upright)
        sim.step(1 / 120, (0.0, 0.15, 0.0))
    recording = sim.stop_recording()
    assert recording.tool == "spatula" and recording.samples.shape == (241, 15)
    again = chahan.replay(chahan.Recording.parse(recording.to_jsonl()))
    assert np.array_equal(again.heights, sim.heights)
    assert again.volumes == sim.volumes


def test_a_recording_that_does_not_parse_names_the_line_and_the_problem():
    text = (RECORDINGS / "shake.jsonl").read_text().splitlines()
    text[3] = text[3].replace('"q":[', '"q":[2,')
    with pytest.raises(chahan.RecordingError) as error:
        chahan.Recording.parse("\n".join(text) + "\n", source="broken.jsonl")
    assert error.value.line == 4
    assert str(error.value).startswith("broken.jsonl: line 4:")
    with pytest.raises(chahan.RecordingError, match="empty file"):
        chahan.Recording.parse("")


def test_a_refused_replay_leaves_the_simulation_untouched():
    sim = chahan.Simulation()
    sim.step(1 / 120, (0.0, 0.15, 0.0))
    before = sim.heights.copy(), sim.time_s
    with pytest.raises(TypeError, match="chahan.Recording"):
        sim.replay("recordings/shake.jsonl")
    with pytest.raises(ValueError, match="hz"):
        sim.replay(chahan.Recording.load(SHIPPED[0]), hz=0.0)
    assert np.array_equal(sim.heights, before[0]) and sim.time_s == before[1]


def test_recording_needs_a_fresh_simulation_and_its_own_step():
    sim = chahan.Simulation()
    sim.step(1 / 120, (0.0, 0.15, 0.0))
    with pytest.raises(RuntimeError, match="reset"):
        sim.start_recording()
    sim.reset()
    sim.start_recording(hz=120.0)
    with pytest.raises(ValueError, match="1/120"):
        sim.step(1 / 60, (0.0, 0.15, 0.0))
    with pytest.raises(RuntimeError, match="during a recording"):
        sim.teleport((0.0, 0.2, 0.0))


def test_interpolation_matches_the_recorded_samples_and_normalises_between_them():
    rec = chahan.Recording.load(RECORDINGS / "tip-out.jsonl")
    t1 = float(rec.samples[10, 0])
    p, q = rec.pose_at(t1)
    assert list(p) + list(q) == rec.samples[10, 1:8].tolist()
    p, q = rec.pose_at(0.5 * (t1 + float(rec.samples[11, 0])))
    assert math.isclose(math.sqrt(sum(c * c for c in q)), 1.0, rel_tol=1e-15)
    assert rec.pose_at(-1.0) == rec.pose_at(0.0)
    with pytest.raises(ValueError, match="not a number"):
        rec.pose_at(float("nan"))
