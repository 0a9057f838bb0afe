import math

import numpy as np
import pytest

import chahan

LEVEL = (0.0, 0.0, 0.0, 1.0)
REST = (0.0, 0.15, 0.0)


def tilted(angle_rad):
    """+x side down by angle_rad (a rotation about z by -angle)."""
    return (0.0, 0.0, math.sin(-0.5 * angle_rad), math.cos(-0.5 * angle_rad))


def test_default_simulation_is_the_thesis_pan_with_a_0_8_litre_serving():
    sim = chahan.Simulation()
    assert sim.lattice_len() == 331
    assert sim.volumes.initial_m3 == pytest.approx(0.0008, rel=1e-12)
    assert sim.wall_height_m() == pytest.approx(0.064)
    outline = sim.outline_xz()
    # A polygon of many sides round the 0.325 m circle.
    assert np.hypot(outline[:, 0], outline[:, 1]).max() == pytest.approx(0.325 / 2, rel=2e-3)
    # The serving's volume is the heights times the equal cell area.
    cell_area = sim.volumes.pan_m3 / sim.heights.sum()
    assert cell_area * sim.heights.sum() == pytest.approx(0.0008, rel=1e-12)


def test_heights_are_a_zero_copy_read_only_view_of_the_model():
    sim = chahan.Simulation()
    sim.heap_mound(0.08)
    heights = sim.heights
    assert heights.dtype == np.float64
    assert not heights.flags.owndata and not heights.flags.writeable
    # Two reads without a step in between see the same memory.
    assert np.shares_memory(heights, sim.heights) or heights.ctypes.data == sim.heights.ctypes.data
    with pytest.raises(ValueError):
        heights[0] = 1.0
    for _ in range(30):
        sim.step(1 / 120, REST, tilted(0.5))
    moved = sim.heights
    # The view read after the steps shows the rice slid towards +x.
    x = sim.lattice_xz()[:, 0]
    assert (moved * x).sum() > 0.0


def test_particle_buffers_are_views_with_four_floats_each():
    sim = chahan.Simulation()
    sim.step(1 / 120, REST, LEVEL)
    ep = sim.ep_particles()
    assert ep.dtype == np.float32 and ep.ndim == 2 and ep.shape[1] == 4 and len(ep) > 0
    assert not ep.flags.owndata
    assert sim.ff_particles.shape[1] == 4 and sim.air_particles.shape[1] == 4
    assert sim.mesh_heights().shape == (331,)
    assert sim.triangles().shape[1] == 3
    assert sim.body_heights("plate").shape == (sim.lattice_len("plate"),)


def test_tipping_the_pan_over_the_plate_serves_rice_and_keeps_the_volume():
    sim = chahan.Simulation()
    for k in range(1, 361):
        t = k / 120
        angle = min(t / 2.0, 1.0) * math.radians(120)
        x = min(t / 1.0, 1.0) * 0.20
        sim.step(1 / 120, (x, 0.22, 0.0), tilted(angle))
    v = sim.volumes
    assert v.plate_m3 + v.counter_m3 > 0.5 * v.initial_m3
    total = v.pan_m3 + v.air_m3 + v.plate_m3 + v.counter_m3 + v.tool_m3
    assert total == pytest.approx(v.initial_m3, rel=1e-9)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda s: s.step(float("nan"), REST, LEVEL), "dt_s must be finite"),
        (lambda s: s.step(0.5, REST, LEVEL), "time step"),
        (lambda s: s.step(1 / 120, (0.0, 0.15), LEVEL), "position_m must have shape (3,)"),
        (lambda s: s.step(1 / 120, REST, (0.0, 0.0, float("nan"), 1.0)), "orientation must be finite"),
        (lambda s: s.step(1 / 120, "up", LEVEL), "position_m must be 3 numbers"),
        (lambda s: s.step(1 / 120, REST, (0.0, 0.0, 0.0, 0.0)), "orientation"),
        (lambda s: s.set_tool("wok", REST, LEVEL), "unknown tool"),
        (lambda s: s.set_param("mu_static", -1.0), "mu"),
        (lambda s: s.heap_mound(5.0), "radius"),
        (lambda s: s.body_heights("lid"), "unknown body"),
    ],
)
def test_bad_input_names_the_problem_and_leaves_the_state_untouched(call, message):
    sim = chahan.Simulation()
    sim.heap_mound(0.08)
    sim.step(1 / 120, REST, tilted(0.2))
    before = (sim.heights.copy(), sim.volumes, sim.time_s, sim.pose.copy())
    with pytest.raises((ValueError, TypeError)) as error:
        call(sim)
    assert message in str(error.value)
    after = (sim.heights.copy(), sim.volumes, sim.time_s, sim.pose.copy())
    assert np.array_equal(before[0], after[0]) and before[1:3] == after[1:3]
    assert np.array_equal(before[3], after[3])


def test_a_closed_simulation_refuses_every_call():
    sim = chahan.Simulation()
    sim.close()
    sim.close()
    for call in (lambda: sim.heights, lambda: sim.step(1 / 120, REST, LEVEL), lambda: sim.volumes, lambda: sim.reset()):
        with pytest.raises(chahan.ClosedError, match="closed"):
            call()


def test_bad_configuration_is_refused_with_the_models_reason():
    with pytest.raises(ValueError, match="lattice"):
        chahan.Simulation(lattice="hex:3")
    with pytest.raises(ValueError, match="container"):
        chahan.Simulation(container="wok")
    with pytest.raises(ValueError, match="volume_m3 must be finite"):
        chahan.Simulation(volume_m3=float("inf"))
    with pytest.raises(ValueError, match="seed"):
        chahan.Simulation(seed=2**40)


def test_reset_with_the_same_seed_gives_the_same_bits():
    def run(sim):
        for k in range(60):
            sim.step(1 / 120, (0.02 * math.sin(k / 5), 0.15, 0.0), tilted(0.3))
        return sim.heights.copy(), sim.ep_particles().copy()

    sim = chahan.Simulation(seed=5)
    h1, p1 = run(sim)
    sim.reset()
    h2, p2 = run(sim)
    assert np.array_equal(h1, h2) and np.array_equal(p1, p2)


def test_a_field_on_the_rice_is_carried_to_where_it_lands_conserved_and_within_its_range():
    sim = chahan.Simulation()
    x = sim.lattice_xz()[:, 0].astype(np.float64)
    share = 0.55 + 0.35 * x / np.abs(x).max()  # an ingredient laid more on the +x side
    assert sim.add_field(share) == 0 and sim.field_count == 1
    registered = sim.field_total(0)
    assert registered == pytest.approx(float(np.sum(share * sim.heights)) * sim.volumes.initial_m3 / float(np.sum(sim.heights)), rel=1e-12)
    for k in range(1, 361):
        t = k / 120
        sim.step(1 / 120, (min(t, 1.0) * 0.20, 0.22, 0.0), tilted(min(t / 2.0, 1.0) * math.radians(120)))
    # This fast tip throws the serving past the plate onto the counter.
    assert sim.volumes.counter_m3 > 0.5 * sim.volumes.initial_m3
    # Conserved over the pan, the plate, the counter and the air, to the books' rounding.
    assert sim.field_total(0) == pytest.approx(registered, rel=1e-9)
    landed = sim.field_values(0, "counter")[sim.body_heights("counter") > 1e-6]
    assert landed.size > 0 and landed.min() >= share.min() - 1e-9 and landed.max() <= share.max() + 1e-9
    # Rice from both sides of the pan landed: the values span more than one source point.
    assert landed.max() - landed.min() > 0.1
    view = sim.field_content(0, "counter")
    assert not view.flags.writeable and view.dtype == np.float64


@pytest.mark.parametrize(
    "values, message",
    [
        (np.full(5, 0.5), "must have shape (331,)"),
        (np.full(331, np.nan), "must be finite"),
        (["egg"] * 331, "must be 331 numbers"),
    ],
)
def test_a_bad_field_is_refused_by_name_and_nothing_is_registered(values, message):
    sim = chahan.Simulation()
    with pytest.raises(chahan.ChahanError) as error:
        sim.add_field(values)
    assert message in str(error.value)
    assert sim.field_count == 0
    with pytest.raises(chahan.ChahanError, match="unknown field 0"):
        sim.field_total(0)
