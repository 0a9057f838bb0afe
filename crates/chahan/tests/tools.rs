//! The spatula and the ladle (tool.rs, tool_heap.rs): push, scoop and carry, serve.
//! World y up; the pan floor centre rests at (0, 0.15, 0) (pan-local = world − that, level);
//! the plate's floor centre is at (0.25, 0.012, 0).

mod common;

use chahan::internals::free_fall::{Bodies, FreeFall, Particle, Phase};
use chahan::internals::heap::Heap;
use chahan::internals::kinematics::Kinematics;
use chahan::internals::shape::{self, ToolKind, ToolParams};
use chahan::internals::spill_boundary;
use chahan::internals::tool::{Tool, ToolBodies};
use chahan::{Container, Lattice, LatticeSpec, PanPose, Quat, SimConfig, Simulation, Vec3};
use common::REST;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

const HZ: f64 = 120.0;
const DT: f64 = 1.0 / HZ;
const Z: Vec3 = Vec3::new(0.0, 0.0, 1.0);
const X: Vec3 = Vec3::new(1.0, 0.0, 0.0);

fn level() -> PanPose {
    PanPose::new(REST, Quat::IDENTITY)
}

/// A pan at rest with the default serving (800 mL) spread evenly, holding `kind`.
fn sim_with(kind: ToolKind, mound: Option<f64>, tool_at: PanPose) -> Simulation {
    let mut sim = Simulation::new(SimConfig {
        lattice: chahan::LatticeSpec::Ring { rings: 16 },
        ..SimConfig::default()
    })
    .unwrap();
    if let Some(r) = mound {
        sim.heap_into_mound(r).unwrap();
    }
    sim.set_tool(Some(kind), tool_at).unwrap();
    sim
}

/// Steps with the pan level and the tool at `tool(t)` for `duration_s`; `each` after every step.
fn run(
    sim: &mut Simulation,
    duration_s: f64,
    tool: impl Fn(f64) -> PanPose,
    mut each: impl FnMut(&Simulation, f64),
) {
    let steps = (duration_s * HZ).round() as usize;
    for k in 1..=steps {
        let t = k as f64 * DT;
        sim.set_tool_pose(tool(t)).unwrap();
        sim.step(DT, level()).unwrap();
        each(sim, t);
    }
}

fn closure(sim: &Simulation) -> f64 {
    sim.volumes().closure_rel_error()
}

/// Largest rice-surface slope between neighbouring pan points, rise per metre.
fn steepest_slope(h: &[f64], l: &chahan::Lattice) -> f64 {
    let mut worst = 0.0f64;
    for (k, p) in l.pairs.iter().enumerate() {
        let (i, j) = (p[0] as usize, p[1] as usize);
        let d = l.pair_offset[k];
        let dist = (d[0] * d[0] + d[1] * d[1]).sqrt();
        worst = worst.max((h[i] - h[j]).abs() / dist);
    }
    worst
}

/// The spatula held upright, its face towards +x (tip down), the tip `gap` above the floor at
/// pan-local x.
fn upright_spatula(x: f64, gap: f64) -> PanPose {
    let q = Quat::from_axis_angle(Z, -core::f64::consts::FRAC_PI_2);
    PanPose::new(REST + Vec3::new(x, 0.045 + gap, 0.0), q)
}

/// Rice (m³) in the blade's band |z| < 5 cm, pan-local x in (lo, hi).
fn band(sim: &Simulation, lo: f64, hi: f64) -> f64 {
    let p = sim.pan();
    (0..p.lattice.len())
        .filter(|&i| p.lattice.x[i] > lo && p.lattice.x[i] < hi && p.lattice.z[i].abs() < 0.05)
        .map(|i| p.height_m[i] * p.lattice.cell_area_m2)
        .sum()
}

#[test]
fn spatula_pushes_rice_ahead_and_it_piles_at_repose() {
    let (x0, x1) = (-0.12, 0.06);
    let mut sim = sim_with(ToolKind::Spatula, None, upright_spatula(x0, 0.001));
    let even = sim.pan().height_m[0];
    let theta = sim.config().params.repose_angle_rad;
    let swept_before = band(&sim, x0, x1);
    let mut worst = 0.0f64;
    // Push along +x at 0.09 m/s on average (2 s), then hold the blade still for 1.5 s.
    run(
        &mut sim,
        3.5,
        |t| upright_spatula(x0 + (x1 - x0) * common::smoothstep(t / 2.0), 0.001),
        |s, _| worst = worst.max(closure(s)),
    );
    assert!(worst < 1e-9, "closure error {worst:e}");
    // Behind the blade, in the band it swept, most of the rice is gone: it went ahead. What
    // stays is the layer under the blade's tip (1 mm over the band: ≈ 14 mL) and what flows
    // back round the blade's ends and from the trench's sides, as behind a bulldozer; none
    // runs through the blade (the collapse stops at it): 11 % measured.
    let behind = band(&sim, x0 + 0.02, x1 - 0.02);
    assert!(
        behind < 0.15 * swept_before,
        "{behind:e} of {swept_before:e} m³ left behind"
    );
    // it piled up against the blade above the even layer,
    let h = &sim.pan().height_m;
    let l = &sim.pan().lattice;
    let peak = (0..l.len())
        .filter(|&i| l.x[i] > x1 && l.x[i] < x1 + 0.03 && l.z[i].abs() < 0.05)
        .map(|i| h[i])
        .fold(0.0, f64::max);
    assert!(
        peak > 2.0 * even,
        "pile {peak} m against the blade vs even {even} m"
    );
    // Lifted out (0.4 s) and left to settle (1 s): no slope past θ (within the collapse
    // tolerance), and as steep as θ on the pile's flank.
    let held = upright_spatula(x1, 0.001);
    run(
        &mut sim,
        1.4,
        |t| {
            PanPose::new(
                held.position_m + Vec3::new(0.0, 0.15 * common::smoothstep(t / 0.4), 0.0),
                held.orientation,
            )
        },
        |s, _| worst = worst.max(closure(s)),
    );
    assert!(worst < 1e-9, "closure error {worst:e}");
    let h = &sim.pan().height_m;
    let slope = steepest_slope(h, &sim.pan().lattice);
    let tan = theta.tan();
    assert!(slope <= tan * 1.05, "slope {slope} exceeds tan θ = {tan}");
    assert!(
        slope >= tan * 0.8,
        "pile flank {slope} below tan θ = {tan}: it spread out flat"
    );
    eprintln!(
        "push: swept {:.0} mL, left behind {:.1} mL, pile {:.1} mm (even {:.1} mm), steepest {:.1}° (θ {:.1}°)",
        swept_before * 1e6,
        behind * 1e6,
        peak * 1e3,
        even * 1e3,
        slope.atan().to_degrees(),
        theta.to_degrees()
    );
}

#[test]
fn tool_never_holds_rice_inside_itself() {
    for kind in [ToolKind::Spatula, ToolKind::Ladle] {
        let start = PanPose::new(REST + Vec3::new(-0.06, 0.08, 0.02), Quat::IDENTITY);
        let mut sim = sim_with(kind, Some(0.09), start);
        let mut checked = 0;
        // Down into the mound, across it tilted, and round: every step, every point it covers.
        run(
            &mut sim,
            3.0,
            |t| {
                let x = -0.06 + 0.04 * t;
                let y = 0.08 - 0.075 * (t.min(1.0));
                let tilt = 0.6 * (t * 2.0).sin();
                let q = Quat::from_axis_angle(Z, tilt).compose(Quat::from_axis_angle(X, 0.3 * t));
                PanPose::new(REST + Vec3::new(x, y, 0.02 * (3.0 * t).cos()), q)
            },
            |s, t| {
                let tl = s.tool().unwrap();
                let pan = s.pan();
                for (j, lo) in shape::underside(&tl.shape, pan, &tl.pose, &s.motion().pose) {
                    let f = pan.height_m[j];
                    assert!(
                        f <= lo.max(0.0) + 1e-12,
                        "{kind:?} t={t}: rice {f} m at point {j} inside the tool (underside {lo} m)"
                    );
                    checked += 1;
                }
                assert!(closure(s) < 1e-9);
            },
        );
        assert!(
            checked > 1000,
            "{kind:?}: only {checked} covered points checked"
        );
    }
}

/// A blade held still as a dam: a bank of rice 6 cm high stands against its face (+x side),
/// bare floor behind it. The avalanche may run round the blade's ends, but not through it:
/// behind the blade, across the middle of its width, the rice stays no higher than the gap
/// under its tip (the only way through, under the blade), every step. (Before the tool was
/// a wall to the collapse, the bank poured into the blade's band of points and the blade,
/// pushing out from its middle, sent half of that on behind it.)
#[test]
fn pushed_rice_does_not_run_back_through_the_blade() {
    let gap = 0.001;
    let bx = 0.0;
    let mut sim = sim_with(ToolKind::Spatula, None, upright_spatula(bx, gap));
    let l = sim.pan().lattice.clone();
    let sp = l.spacing_m;
    let bank: Vec<f64> = (0..l.len())
        .map(|i| {
            let (x, z) = (l.x[i], l.z[i]);
            if x > bx + 1.5 * sp && x < bx + 0.06 && z.abs() < 0.04 {
                0.06
            } else {
                0.0
            }
        })
        .collect();
    sim.set_pan_heights(&bank).unwrap();
    let banked: f64 = sim.volumes().pan_m3;
    let behind = |i: usize| l.x[i] < bx - 1.5 * sp && l.x[i] > bx - 0.06 && l.z[i].abs() < 0.02;
    let mut worst = 0.0f64;
    let mut highest = 0.0f64;
    run(
        &mut sim,
        2.0,
        |_| upright_spatula(bx, gap),
        |s, _| {
            worst = worst.max(closure(s));
            let h = &s.pan().height_m;
            for i in (0..l.len()).filter(|&i| behind(i)) {
                highest = highest.max(h[i]);
            }
        },
    );
    assert!(worst < 1e-9, "closure error {worst:e}");
    let v = sim.volumes();
    assert!(
        v.pan_m3 > 0.99 * banked,
        "the bank stays in the pan ({:e} of {banked:e} m³)",
        v.pan_m3
    );
    // The bank did collapse (it is no 6 cm block any more): there was an avalanche to stop.
    let top = sim.pan().height_m.iter().cloned().fold(0.0, f64::max);
    assert!(top < 0.05, "the bank stood at {top} m: no avalanche");
    assert!(
        highest <= gap + 1e-9,
        "rice {highest} m high behind the blade (gap under its tip {gap} m)"
    );
    eprintln!(
        "dam: bank {:.0} mL, highest behind the blade {:.2} mm (gap {:.1} mm), bank top now {:.1} mm",
        banked * 1e6,
        highest * 1e3,
        gap * 1e3,
        top * 1e3
    );
}

/// The bodies a tool held beside the pan meets: the pan, a plate, the counter and a pool of
/// free-fall particles, with their poses; the tool's stages run in the simulation's order.
struct BesideThePan {
    pan: Heap,
    pan_pose: PanPose,
    plate: Heap,
    plate_pose: PanPose,
    counter: Heap,
    counter_pose: PanPose,
    pool: FreeFall,
}

impl BesideThePan {
    fn new() -> Self {
        let heap = |c: Container, spec: LatticeSpec| {
            let l = Lattice::new(&c, spec).unwrap();
            Heap::new(c, l)
        };
        BesideThePan {
            pan: heap(Container::round_pan(), LatticeSpec::Ring { rings: 10 }),
            pan_pose: level(),
            plate: heap(
                Container::regular_polygon(0.12, 32, 0.02),
                LatticeSpec::Ring { rings: 8 },
            ),
            plate_pose: PanPose::new(Vec3::new(0.6, 0.012, 0.0), Quat::IDENTITY),
            counter: heap(
                Container::rectangle(1.6, 0.8, 0.0),
                LatticeSpec::Square { spacing_m: 0.01 },
            ),
            counter_pose: PanPose::new(Vec3::ZERO, Quat::IDENTITY),
            pool: FreeFall::default(),
        }
    }

    fn bodies(&mut self) -> ToolBodies<'_> {
        ToolBodies {
            pan: &mut self.pan,
            pan_pose: &self.pan_pose,
            plate: &mut self.plate,
            plate_pose: &self.plate_pose,
            counter: &mut self.counter,
            counter_pose: &self.counter_pose,
            free_fall: &mut self.pool,
        }
    }

    /// One step with the tool held at `at`: it enters, the pool flies, it finishes. Returns
    /// what the tool caught, m³.
    fn step(&mut self, tool: &mut Tool, at: PanPose, p: &chahan::Params, step: u64) -> f64 {
        tool.requested = at;
        tool.enter(DT, self.bodies(), p);
        let caught = tool.stats.caught_m3;
        let motion = *Kinematics::at_rest(self.pan_pose, p.gravity_m_s2).motion();
        self.pool.advance(
            DT,
            p.gravity_m_s2,
            &motion,
            Bodies {
                pan: &mut self.pan,
                plate: &mut self.plate,
                plate_pose: &self.plate_pose,
                counter: &mut self.counter,
                counter_pose: &self.counter_pose,
                repose_angle_rad: p.repose_angle_rad,
            },
        );
        tool.finish(DT, self.bodies(), p, true, 7, step);
        caught
    }
}

/// A 16 × 16 grid of still particles of `drop_m3` each, a centimetre apart, let go 10 cm above
/// the top of a `kind` held level at `centre`; returns them and how many stand over the
/// blade's top face (the bowl's rim), from the geometry.
fn grid_over_the_tool(
    kind: ToolKind,
    tp: &ToolParams,
    centre: Vec3,
    pan_pose: PanPose,
    drop_m3: f64,
) -> (Vec<Particle>, usize) {
    let mut grid = Vec::new();
    let mut over = 0usize;
    for i in 0..16 {
        for k in 0..16 {
            let (x, z) = (-0.0803 + 0.01 * i as f64, -0.0757 + 0.01 * k as f64);
            let hit = match kind {
                ToolKind::Spatula => {
                    x.abs() < 0.5 * tp.blade_length_m && z.abs() < 0.5 * tp.blade_width_m
                }
                ToolKind::Ladle => x * x + z * z < tp.bowl_radius_m * tp.bowl_radius_m,
            };
            over += hit as usize;
            let w = centre + Vec3::new(x, 0.10 + tp.bowl_depth_m, z);
            grid.push(Particle {
                position_m: w,
                velocity_m_s: Vec3::ZERO,
                volume_m3: drop_m3,
                content: [0.0; chahan::MAX_FIELDS],
                diameter_m: 0.005,
                phase: Phase::Flight,
                previous_local_m: pan_pose.to_local(w),
                inside_pan: false,
            });
        }
    }
    (grid, over)
}

/// Rice falling onto a tool held beside the pan lands on it, not through it: a grid of
/// free-fall particles let go 10 cm above a level blade (and a ladle) over the counter. Those
/// whose vertical line meets the blade's 9 × 10 cm top face (the bowl's 9 cm rim) end on the
/// tool — counted from the geometry, not the model — and the rest on the counter, every
/// millilitre accounted for. The tool's stages run in the simulation's order (enter, the
/// pool's flight, finish).
#[test]
fn rice_falling_onto_the_tool_lands_on_it() {
    let p = chahan::Params::default();
    let centre = Vec3::new(-0.5, 0.06, 0.0); // well clear of the pan (radius 0.16 m at x = 0)
    let drop = 1e-7; // m³ a particle
    for kind in [ToolKind::Spatula, ToolKind::Ladle] {
        let tp = ToolParams::default();
        let mut scene = BesideThePan::new();
        let at = PanPose::new(centre, Quat::IDENTITY);
        let mut tool = Tool::new(kind, tp.clone(), at, &p, scene.pan_pose, scene.plate_pose);
        let (grid, over) = grid_over_the_tool(kind, &tp, centre, scene.pan_pose, drop);
        scene.pool.particles = grid;
        let total = 256.0 * drop;
        let caught: f64 = (0..120u64).map(|k| scene.step(&mut tool, at, &p, k)).sum();
        let on_tool = tool.volume_m3() + tool.air_m3();
        let on_counter = scene.counter.volume_m3();
        assert!(
            scene.pool.particles.is_empty(),
            "{kind:?}: particles still falling"
        );
        assert!(
            ((on_tool + on_counter) / total - 1.0).abs() < 1e-12,
            "{kind:?}: closure {} of {total:e} m³",
            on_tool + on_counter
        );
        assert!(
            (caught / drop - over as f64).abs() < 1e-6,
            "{kind:?}: {:.1} particles caught, {over} fell over the tool",
            caught / drop
        );
        // A few run off again over the lipless blade's edge, where the grains landed last.
        assert!(
            on_tool > 0.9 * caught,
            "{kind:?}: {:.1} of {over} caught particles still on the tool",
            on_tool / drop
        );
        eprintln!(
            "{kind:?}: {:.1} of 256 particles caught ({over} over the tool), {:.1} on it now, {:.1} on the counter",
            caught / drop,
            on_tool / drop,
            on_counter / drop
        );
    }
}

/// The spatula flat (face up), blade centre at pan-local (x, y, 0), tilted `tilt` about the
/// blade's width (tip down for positive).
fn flat_spatula(x: f64, y: f64, tilt: f64) -> PanPose {
    PanPose::new(REST + Vec3::new(x, y, 0.0), Quat::from_axis_angle(Z, -tilt))
}

/// A spatula asked to slide flat under a 9 cm mound from the side (1.5 s), lift above the rim
/// (1 s) and hold, for `duration_s`. Held flat this low, the 25° handle meets the pan's rim
/// unless the blade's centre is at x ≳ +0.007 m, so the clamp keeps it there, under the mound,
/// from its first step (taken up there at rest, not flung in from x = −0.11 m): it takes up
/// what lies over it.
fn scooped_from_the_side(duration_s: f64) -> Simulation {
    let mut sim = sim_with(
        ToolKind::Spatula,
        Some(0.09),
        flat_spatula(-0.11, 0.006, 0.0),
    );
    let path = |t: f64| {
        let x = -0.11 + 0.11 * common::smoothstep(t / 1.5);
        let y = 0.006 + 0.12 * common::smoothstep((t - 1.7) / 1.0);
        flat_spatula(x, y, 0.0)
    };
    run(&mut sim, duration_s, path, |_, _| {});
    sim
}

#[test]
fn scooped_rice_rides_on_the_blade_until_tilted() {
    // Scooped, lifted and held 1 s.
    let mut sim = scooped_from_the_side(3.7);
    let blade = sim.tool().unwrap().heap.container.clone();
    let theta = sim.config().params.repose_angle_rad;
    let capacity = |tilt: f64| spill_boundary::capacity_m3(&blade, theta, tilt, 0.001);
    let level_v = sim.volumes().tool_m3;
    assert!(
        level_v > 0.4 * capacity(0.0) && level_v <= 1.02 * capacity(0.0),
        "on the level blade {level_v:e} m³; the blade holds {:e} m³ at θ",
        capacity(0.0)
    );
    // Carried level for another second: it rides.
    let hold = flat_spatula(0.0, 0.126, 0.0);
    run(&mut sim, 1.0, |_| hold, |_, _| {});
    let carried = sim.volumes().tool_m3;
    assert!(
        carried > 0.97 * level_v,
        "{carried:e} of {level_v:e} m³ left on a level blade"
    );
    // Tilted past θ (60° tip down, eased over 0.5 s, held 1.5 s): it slides off.
    let (before_landed, mut worst) = (sim.volumes(), 0.0f64);
    run(
        &mut sim,
        2.0,
        |t| flat_spatula(0.0, 0.126, 60f64.to_radians() * common::smoothstep(t / 0.5)),
        |s, _| worst = worst.max(closure(s)),
    );
    let v = sim.volumes();
    assert!(capacity(60f64.to_radians()) == 0.0);
    assert!(
        v.tool_m3 < 0.02 * carried,
        "{:e} m³ still on the tilted blade",
        v.tool_m3
    );
    // It fell off as particles and landed (in the pan below, or beyond).
    let landed = (v.pan_m3 + v.plate_m3 + v.counter_m3)
        - (before_landed.pan_m3 + before_landed.plate_m3 + before_landed.counter_m3);
    assert!(
        landed > 0.9 * carried,
        "landed {landed:e} of {carried:e} m³"
    );
    assert!(worst < 1e-9, "closure {worst:e}");
}

/// Rice that runs off a blade held inside the pan (below its rim) falls into the pan, not
/// through it: a scoop is lowered to 5.5 cm over the floor (the rim is at 6.4 cm) and tipped 45°
/// there; what it sheds (most of it: the rest is held where the tip meets the rice) lands in
/// the pan within the 1.5 s it is held, none on the counter or the plate, none left hanging
/// in the air, and the books stay closed.
#[test]
fn rice_run_off_a_blade_inside_the_pan_lands_in_the_pan() {
    let mut sim = scooped_from_the_side(3.7);
    let carried = sim.volumes().tool_m3;
    assert!(carried > 20e-6, "only {carried:e} m³ scooped");
    let mut worst = 0.0f64;
    let low = |t: f64| 0.126 - 0.071 * common::smoothstep(t / 0.5);
    run(&mut sim, 0.6, |t| flat_spatula(0.0, low(t), 0.0), |_, _| {});
    run(
        &mut sim,
        2.0,
        |t| flat_spatula(0.0, 0.055, 45f64.to_radians() * common::smoothstep(t / 0.5)),
        |s, _| worst = worst.max(closure(s)),
    );
    let v = sim.volumes();
    assert!(
        v.tool_m3 < 0.5 * carried,
        "{:e} of {carried:e} m³ still on the tipped blade",
        v.tool_m3
    );
    assert!(
        v.counter_m3 == 0.0 && v.plate_m3 == 0.0,
        "rice left the pan: {:e} m³ on the counter, {:e} on the plate",
        v.counter_m3,
        v.plate_m3
    );
    assert!(v.air_m3 == 0.0, "{:e} m³ still in the air", v.air_m3);
    assert!(worst < 1e-9, "closure {worst:e}");
}

/// A flick of the wrist: a blade carrying a scoop is tipped 60° in 0.08 s. The rice runs off
/// at the avalanche's rate, not all at once: from 10 % to 90 % of it gone takes longer than the
/// whole heap would take to slide off as one block with Coulomb friction at θ
/// (`a = g (sin 60° − cos 60° tan θ)`, 9 cm in `√(2 L / a)` ≈ 0.19 s), and no step sheds more
/// than a flowing layer (`h_f` deep at the avalanche speed `u`, `Params::flow_depth_m`,
/// `avalanche_speed_m_s`) carries over the blade's whole edge, three times over (a lattice
/// point has up to three downhill neighbours).
#[test]
fn rice_slides_off_a_tipped_blade_at_the_avalanche_rate() {
    let mut sim = scooped_from_the_side(4.7);
    let carried = sim.volumes().tool_m3;
    assert!(carried > 50e-6, "only {carried:e} m³ scooped");
    let p = sim.config().params.clone();
    let tp = ToolParams::default();
    let (mut worst_step, mut t10, mut t90, mut worst) = (0.0f64, None, None, 0.0f64);
    run(
        &mut sim,
        2.0,
        |t| {
            flat_spatula(
                0.0,
                0.126,
                60f64.to_radians() * common::smoothstep(t / 0.08),
            )
        },
        |s, t| {
            worst_step = worst_step.max(s.tool().unwrap().stats.spilled_m3);
            let v = s.volumes().tool_m3;
            if v < 0.9 * carried && t10.is_none() {
                t10 = Some(t);
            }
            if v < 0.1 * carried && t90.is_none() {
                t90 = Some(t);
            }
            worst = worst.max(closure(s));
        },
    );
    assert!(worst < 1e-9, "closure {worst:e}");
    let (t10, t90) = (t10.unwrap(), t90.expect("the rice left the tipped blade"));
    let theta = p.repose_angle_rad;
    let a = p.gravity_m_s2 * (60f64.to_radians().sin() - 60f64.to_radians().cos() * theta.tan());
    let block_s = (2.0 * tp.blade_length_m / a).sqrt();
    assert!(
        t90 - t10 > block_s,
        "10 % to 90 % shed in {:.3} s; a block slides off in {block_s:.3} s",
        t90 - t10
    );
    let perimeter = 2.0 * (tp.blade_length_m + tp.blade_width_m);
    let layer = 3.0 * p.avalanche_speed_m_s * p.flow_depth_m * perimeter * DT;
    assert!(
        worst_step <= layer,
        "{:.2} mL in one step; the flowing layer carries {:.2} mL",
        worst_step * 1e6,
        layer * 1e6
    );
    eprintln!(
        "tipped blade: {:.0} mL shed, 10 % → 90 % in {:.3} s (block {block_s:.3} s), at most {:.2} mL a step (layer bound {:.2})",
        carried * 1e6,
        t90 - t10,
        worst_step * 1e6,
        layer * 1e6
    );
}

/// The ladle upright, bowl bottom at pan-local (x, y, z) in `frame`'s coordinates (world offset
/// from the pan's rest), turned by `turn` about its handle (x).
fn ladle(p: Vec3, turn: f64) -> PanPose {
    PanPose::new(REST + p, Quat::from_axis_angle(X, turn))
}

/// What a tool takes out of the pan is out of what the slide's volume correction keeps there
/// (2.16, 2.17: the pan holds what it held, less what left it): a ladle scoops from a level
/// pan and is lifted clear, then the pan tilts to 30° (past static friction, short of a
/// spill) and the group slides. Over the slide the pan's rice stays what the scoop left, and
/// the books (pan + tool + air + plate + counter) stay closed to 1e-9 at every step.
#[test]
fn rice_scooped_out_is_not_put_back_by_the_slide() {
    let mut sim = sim_with(
        ToolKind::Ladle,
        Some(0.09),
        ladle(Vec3::new(0.0, 0.09, 0.0), 0.0),
    );
    let lifted = |t: f64| {
        let down = Vec3::new(0.0, 0.09 - 0.087 * common::smoothstep(t / 1.0), 0.0);
        ladle(
            down + Vec3::new(0.0, 0.12 * common::smoothstep((t - 1.2) / 1.0), 0.0),
            0.0,
        )
    };
    run(&mut sim, 2.5, lifted, |_, _| {});
    let scooped = sim.volumes().tool_m3;
    assert!(scooped > 60e-6, "only {scooped:e} m³ in the ladle");
    let left = sim.pan().volume_m3();
    let held = lifted(2.5);
    let (mut slid_m, mut worst) = (0.0f64, 0.0f64);
    for k in 1..=240 {
        let tilt = 30f64.to_radians() * common::smoothstep(k as f64 / 120.0);
        sim.set_tool_pose(held).unwrap();
        sim.step(DT, PanPose::new(REST, Quat::from_axis_angle(Z, -tilt)))
            .unwrap();
        slid_m += sim.stats().centroid_shift_m.abs();
        worst = worst.max(closure(&sim));
        let pan = sim.pan().volume_m3();
        assert!(
            (pan / left - 1.0).abs() < 1e-9,
            "step {k}: the pan holds {pan:e} m³, the scoop left {left:e}"
        );
    }
    assert!(
        slid_m > 0.01,
        "the group slid only {slid_m} m: no volume correction ran"
    );
    assert!(worst < 1e-9, "closure {worst:e}");
}

#[test]
fn ladle_turned_over_the_plate_leaves_a_dome() {
    let mut sim = sim_with(
        ToolKind::Ladle,
        Some(0.09),
        ladle(Vec3::new(0.0, 0.09, 0.0), 0.0),
    );
    // Down into the mound (1 s), up above the rim (1 s), over the plate (1 s).
    let plate = Vec3::new(0.25, 0.012, 0.0) - REST; // plate floor, relative to the pan's rest
    let over_plate = Vec3::new(plate.x, plate.y + 0.09, 0.0);
    let path = move |t: f64| {
        let down = Vec3::new(0.0, 0.09 - 0.087 * common::smoothstep(t / 1.0), 0.0);
        let up = down + Vec3::new(0.0, 0.12 * common::smoothstep((t - 1.2) / 1.0), 0.0);
        let over = up + (over_plate - up) * common::smoothstep((t - 2.3) / 1.0);
        ladle(over, 0.0)
    };
    run(&mut sim, 3.4, path, |_, _| {});
    let packed = sim.volumes().tool_m3;
    assert!(packed > 60e-6, "only {packed:e} m³ in the ladle");
    // Turned over quickly (0.3 s) and held 1 s.
    let mut worst = 0.0f64;
    run(
        &mut sim,
        1.3,
        |t| {
            ladle(
                over_plate,
                core::f64::consts::PI * common::smoothstep(t / 0.3),
            )
        },
        |s, _| worst = worst.max(closure(s)),
    );
    assert!(worst < 1e-9);
    let v = sim.volumes();
    assert!(v.tool_m3 == 0.0, "{:e} m³ stuck in the ladle", v.tool_m3);
    assert!(
        v.plate_m3 > 0.9 * packed,
        "{:e} of {packed:e} m³ on the plate",
        v.plate_m3
    );
    // The dome against a loose cone of the same volume at θ (the analytic reference):
    let theta = sim.config().params.repose_angle_rad;
    let packed_theta = ToolParams::default().packed_repose_angle_rad;
    let cone_h = (3.0 * v.plate_m3 * theta.tan().powi(2) / core::f64::consts::PI).cbrt();
    let cone_r = cone_h / theta.tan();
    let p = sim.plate();
    let l = &p.lattice;
    let peak = p.height_m.iter().cloned().fold(0.0, f64::max);
    let centre = (0..l.len())
        .max_by(|&a, &b| p.height_m[a].total_cmp(&p.height_m[b]))
        .unwrap();
    let footprint = (0..l.len())
        .filter(|&i| p.height_m[i] > 0.02 * peak)
        .map(|i| ((l.x[i] - l.x[centre]).powi(2) + (l.z[i] - l.z[centre]).powi(2)).sqrt())
        .fold(0.0, f64::max);
    let slope = steepest_slope(&p.height_m, l).atan().to_degrees();
    // It stands steeper than loose rice can, up to the packed angle, on a smaller footprint.
    assert!(
        slope > theta.to_degrees() + 10.0 && slope <= packed_theta.to_degrees() + 2.0,
        "dome flank {slope:.1}° (loose θ {:.1}°, packed {:.1}°)",
        theta.to_degrees(),
        packed_theta.to_degrees()
    );
    assert!(
        footprint < cone_r,
        "footprint radius {footprint} m vs loose cone {cone_r} m"
    );
    eprintln!(
        "dome: {:.0} mL, peak {:.1} mm, footprint r {:.1} mm, steepest {slope:.1}°; loose cone: h {:.1} mm, r {:.1} mm",
        v.plate_m3 * 1e6,
        peak * 1e3,
        footprint * 1e3,
        cone_h * 1e3,
        cone_r * 1e3
    );
}

#[test]
fn tool_stops_at_the_pan_floor_and_wall() {
    let mut sim = sim_with(ToolKind::Spatula, None, flat_spatula(0.0, 0.05, 0.0));
    // Pressed 3 cm through the floor, then driven 10 cm through the +x wall.
    run(
        &mut sim,
        1.0,
        |t| flat_spatula(0.15 * t, 0.05 - 0.08 * t.min(1.0), 0.0),
        |s, _| {
            let tl = s.tool().unwrap();
            let pan_pose = s.motion().pose;
            for smp in &tl.shape.samples {
                for q in [smp.a, smp.b] {
                    let l = pan_pose.to_local(tl.pose.to_world(q));
                    assert!(l.y >= -1e-9, "tool sample {l:?} below the floor");
                    let d = s.pan().container.inside_distance(l.x, l.z);
                    assert!(d >= -1e-9 || l.y >= s.pan().container.wall_height_m());
                }
            }
        },
    );
    assert!(sim.tool().unwrap().stats.clamped);
}

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0x7001),
        failure_persistence: None,
        max_shrink_iters: 32,
        ..Config::default()
    }
}

proptest! {
    #![proptest_config(config(10))]

    /// Random smooth tool paths through a random serving (with the pan tilting a little): no
    /// NaN, no negative height, closure to 1e-9, nothing inside the tool.
    #[test]
    fn random_tool_paths_keep_the_rice_finite_closed_and_outside_the_tool(
        ladle_tool in any::<bool>(),
        mound in 0.05f64..0.12,
        a in prop::array::uniform6(-1.0f64..1.0),
        f in prop::array::uniform3(0.3f64..2.5),
        tilt in 0.0f64..0.4,
    ) {
        let kind = if ladle_tool { ToolKind::Ladle } else { ToolKind::Spatula };
        let path = move |t: f64| {
            let x = 0.1 * a[0] * (f[0] * t).sin();
            let z = 0.08 * a[1] * (f[1] * t).cos();
            let y = 0.05 + 0.05 * (f[2] * t + a[2]).sin();
            let q = Quat::from_axis_angle(Z, 1.5 * a[3] * (f[0] * t).sin())
                .compose(Quat::from_axis_angle(X, 2.0 * a[4] * t));
            PanPose::new(REST + Vec3::new(x, y, z), q)
        };
        let mut sim = sim_with(kind, Some(mound), path(0.0));
        for k in 1..=360 {
            let t = k as f64 * DT;
            sim.set_tool_pose(path(t)).unwrap();
            let pan = PanPose::new(REST, Quat::from_axis_angle(Z, -tilt * (a[5] * t).sin()));
            sim.step(DT, pan).unwrap();
            let v = sim.volumes();
            prop_assert!(v.closure_rel_error() < 1e-9, "step {}: closure {:e}", k, v.closure_rel_error());
            let tl = sim.tool().unwrap();
            for h in [&sim.pan().height_m, &sim.plate().height_m, &tl.heap.height_m] {
                prop_assert!(h.iter().all(|f| f.is_finite() && *f >= 0.0), "step {}: bad height", k);
            }
            for (j, lo) in shape::underside(&tl.shape, sim.pan(), &tl.pose, &sim.motion().pose) {
                prop_assert!(sim.pan().height_m[j] <= lo.max(0.0) + 1e-12, "step {}: rice inside the tool at {}", k, j);
            }
        }
    }
}

/// The shipped recording (written by `chahan make-recordings`) with the CLI's default scene.
fn replay_shipped(name: &str) -> Simulation {
    let path = format!("{}/../../recordings/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let rec = chahan::recording::parse(&text).unwrap();
    let mut sim = Simulation::new(SimConfig::default()).unwrap();
    let mut worst = 0.0f64;
    chahan::replay::replay(&mut sim, &rec, 120.0, |s, _| {
        worst = worst.max(s.volumes().closure_rel_error())
    })
    .unwrap();
    assert!(worst < 1e-9, "{name}: closure {worst:e}");
    sim
}

#[test]
fn scoop_to_plate_serves_at_least_a_fifth_of_the_serving() {
    let sim = replay_shipped("scoop-to-plate.jsonl");
    let v = sim.volumes();
    let share = v.plate_m3 / v.initial_m3;
    assert!(share >= 0.2, "plate share {share}");
    assert!(
        v.counter_m3 < 0.01 * v.initial_m3,
        "{:e} m³ on the counter",
        v.counter_m3
    );
    eprintln!(
        "scoop-to-plate: {:.1} % of the serving on the plate",
        100.0 * share
    );
}

#[test]
fn spatula_push_moves_the_rice_to_the_far_side() {
    let sim = replay_shipped("spatula-push.jsonl");
    let p = sim.pan();
    let side = |sign: f64| -> f64 {
        (0..p.lattice.len())
            .filter(|&i| p.lattice.x[i] * sign > 0.0)
            .map(|i| p.height_m[i] * p.lattice.cell_area_m2)
            .sum()
    };
    let (far, near) = (side(1.0), side(-1.0));
    assert!(far > 2.0 * near, "+x side {far:e} m³, -x side {near:e} m³");
}

#[test]
fn version_1_recordings_read_and_write_back_unchanged() {
    for name in [
        "tilt-to-spill.jsonl",
        "shake.jsonl",
        "slide-wall-to-wall.jsonl",
        "tip-out.jsonl",
    ] {
        let path = format!("{}/../../recordings/{name}", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap();
        let rec = chahan::recording::parse(&text).unwrap();
        assert!(text.contains("\"version\":1"));
        assert_eq!(rec.tool, None, "{name}");
        assert!(rec.samples.iter().all(|s| s.tool.is_none()));
        assert_eq!(
            rec.to_jsonl(),
            text,
            "{name} does not write back byte for byte"
        );
    }
    // And replaying one never takes up a tool.
    let sim = replay_shipped("tilt-to-spill.jsonl");
    assert!(sim.tool().is_none());
    assert_eq!(sim.volumes().tool_m3, 0.0);
}

/// The web app's pour swing (`web/src/input/pan-driver.ts`, `POUR_SWING`): as it tilts towards
/// the plate the pan moves towards it and up, as a cook's hand does. A slow mouse-like pour
/// (the tilt target stepping 0.05 rad every 0.3 s up to 80°) then serves what it pours.
fn pour(swing: [f64; 2]) -> chahan::Volumes {
    let mut sim = Simulation::new(SimConfig::default()).unwrap();
    sim.heap_into_mound(0.1).unwrap();
    for k in 1..=(12.0 * HZ) as usize {
        let t = k as f64 * DT;
        let beta = (t * 0.05 / 0.3).min(1.4);
        let u = ((beta - 0.15) / 0.9).clamp(0.0, 1.0);
        let s = u * u * (3.0 - 2.0 * u);
        let pose = PanPose::new(
            REST + Vec3::new(swing[0] * s, swing[1] * s, 0.0),
            Quat::from_axis_angle(Z, -beta),
        );
        sim.step(DT, pose).unwrap();
    }
    sim.volumes()
}

#[test]
fn pan_swung_over_the_plate_as_it_tilts_serves_what_it_pours() {
    let share = |v: chahan::Volumes| v.plate_m3 / (v.initial_m3 - v.pan_m3);
    let (fixed, swung) = (pour([0.0, 0.0]), pour([0.12, 0.04]));
    assert!(
        swung.initial_m3 - swung.pan_m3 > 0.3 * swung.initial_m3,
        "it poured"
    );
    assert!(
        share(swung) > 0.8,
        "swung: {:.2} of what left reached the plate",
        share(swung)
    );
    assert!(
        share(swung) > share(fixed),
        "tilting in place serves {:.2}",
        share(fixed)
    );
    eprintln!(
        "pour share: {:.0} % swung, {:.0} % tilted in place",
        100.0 * share(swung),
        100.0 * share(fixed)
    );
}
