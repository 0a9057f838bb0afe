//! Properties over random scenes (proptest): random convex containers, lattices, servings and
//! smooth random motions (tilts, turn-overs, translations, shaking) stepped at random time
//! steps in [1/240, 1/30] s. Whatever happens: no NaN anywhere, no negative height, the
//! volume books close (pan + air + landed = initial, 2.16/2.17 and 3.11/3.12), no negative
//! spill carry; and bad input (`step` with a NaN/zero/huge time step, a NaN or far pose, a
//! zero quaternion; `teleport` and `set_pan_heights` with bad values) is refused with an
//! error and leaves the state exactly as it was.
//!
//! The proptest RNG seed is fixed so CI is reproducible; set `PROPTEST_RNG_SEED` (and
//! `PROPTEST_CASES`) to explore further.

mod common;

use chahan::{Container, LatticeSpec, PanPose, Quat, SimConfig, Simulation, Vec3};
use common::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

fn config(cases: u32) -> Config {
    let default = Config::default();
    Config {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            default.cases
        } else {
            cases
        },
        rng_seed: if std::env::var_os("PROPTEST_RNG_SEED").is_some() {
            default.rng_seed
        } else {
            RngSeed::Fixed(0x000c_4a4a)
        },
        failure_persistence: None,
        max_shrink_iters: 64,
        ..default
    }
}

/// Convex hull (counter-clockwise, no collinear points) of `pts` (monotone chain).
fn hull(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    pts.dedup();
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut lower: Vec<[f64; 2]> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<[f64; 2]> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// A random convex floor around the pan-local origin: one vertex in each of `n` equal
/// sectors (so the origin is well inside), at 0.08–0.25 m, then the convex hull.
fn floor() -> impl Strategy<Value = Vec<[f64; 2]>> {
    (5usize..=12).prop_flat_map(|n| {
        prop::collection::vec((0.0f64..0.8, 0.08f64..0.25), n).prop_map(move |v| {
            let pts = v
                .iter()
                .enumerate()
                .map(|(k, &(u, r))| {
                    let a = core::f64::consts::TAU * (k as f64 + u) / n as f64;
                    [r * a.cos(), r * a.sin()]
                })
                .collect();
            hull(pts)
        })
    })
}

#[derive(Clone, Debug)]
enum LatticeKind {
    /// Ring lattice whose spacing is about this, m.
    Ring(f64),
    Square(f64),
}

fn lattice() -> impl Strategy<Value = LatticeKind> {
    prop_oneof![
        (0.01f64..0.03).prop_map(LatticeKind::Ring),
        (0.01f64..0.03).prop_map(LatticeKind::Square),
    ]
}

fn spec(kind: &LatticeKind, container: &Container) -> LatticeSpec {
    match *kind {
        LatticeKind::Ring(h) => LatticeSpec::Ring {
            rings: ((container.inradius_m() / h - 0.5).round() as u32).max(2),
        },
        LatticeKind::Square(h) => LatticeSpec::Square { spacing_m: h },
    }
}

/// One key pose of a random motion: reached after `duration_s` with smoothstep easing.
#[derive(Clone, Debug)]
struct Key {
    duration_s: f64,
    /// Rotation about world x and world z, deg (up to a turn-over).
    tilt_deg: [f64; 2],
    /// Offset of the pan from its rest position, m.
    offset_m: [f64; 3],
    /// Shake amplitude along world x at this key, m.
    shake_m: f64,
}

/// A key whose tilts reach at most `max_tilt_deg` about either axis.
fn key(max_tilt_deg: f64) -> impl Strategy<Value = Key> {
    let m = max_tilt_deg;
    (
        0.3f64..1.2,
        (-m..m, -m..m),
        (-0.15f64..0.15, -0.05f64..0.15, -0.15f64..0.15),
        prop_oneof![Just(0.0), 0.0f64..0.03],
    )
        .prop_map(|(duration_s, (ax, az), (dx, dy, dz), shake_m)| Key {
            duration_s,
            tilt_deg: [ax, az],
            offset_m: [dx, dy, dz],
            shake_m,
        })
}

#[derive(Clone, Debug)]
struct Motion {
    keys: Vec<Key>,
    shake_hz: f64,
}

impl Motion {
    fn pose(&self, t: f64) -> PanPose {
        let (mut t0, mut prev) = (0.0, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let mut cur = prev;
        for k in &self.keys {
            let next = [
                k.tilt_deg[0],
                k.tilt_deg[1],
                k.offset_m[0],
                k.offset_m[1],
                k.offset_m[2],
                k.shake_m,
            ];
            let u = smoothstep((t - t0) / k.duration_s);
            cur = std::array::from_fn(|i| prev[i] + (next[i] - prev[i]) * u);
            if t < t0 + k.duration_s {
                break;
            }
            t0 += k.duration_s;
            prev = next;
        }
        let q = Quat::from_axis_angle(Vec3::new(1.0, 0.0, 0.0), cur[0].to_radians()).compose(
            Quat::from_axis_angle(Vec3::new(0.0, 0.0, 1.0), cur[1].to_radians()),
        );
        let shake = cur[5] * (core::f64::consts::TAU * self.shake_hz * t).sin();
        PanPose::new(REST + Vec3::new(cur[2] + shake, cur[3], cur[4]), q)
    }
}

/// Gentle (sliding only), strong (spilling) or wild (turning over) motions.
fn motion() -> impl Strategy<Value = Motion> {
    prop_oneof![Just(25.0), Just(65.0), Just(160.0)].prop_flat_map(|max_tilt_deg| {
        (prop::collection::vec(key(max_tilt_deg), 2..=6), 1.0f64..4.0)
            .prop_map(|(keys, shake_hz)| Motion { keys, shake_hz })
    })
}

#[derive(Clone, Debug)]
struct Scene {
    floor: Vec<[f64; 2]>,
    wall_m: f64,
    lattice: LatticeKind,
    /// Serving as a fraction of floor area × wall height.
    fill: f64,
    seed: u64,
    motion: Motion,
    dts: Vec<f64>,
}

fn scene(max_steps: usize) -> impl Strategy<Value = Scene> {
    (
        floor(),
        0.02f64..0.08,
        lattice(),
        0.01f64..0.9,
        any::<u64>(),
        motion(),
        prop::collection::vec(1.0 / 240.0..1.0 / 30.0, max_steps / 2..=max_steps),
    )
        .prop_map(|(floor, wall_m, lattice, fill, seed, motion, dts)| Scene {
            floor,
            wall_m,
            lattice,
            fill,
            seed,
            motion,
            dts,
        })
}

fn build(sc: &Scene) -> Result<Simulation, TestCaseError> {
    let container = Container::new(&sc.floor, sc.wall_m)
        .map_err(|e| TestCaseError::fail(format!("a convex hull was refused: {e}")))?;
    let volume_m3 = sc.fill * container.area_m2() * sc.wall_m;
    let lattice = spec(&sc.lattice, &container);
    Simulation::new(SimConfig {
        container,
        lattice,
        volume_m3,
        seed: sc.seed,
        ..Default::default()
    })
    .map_err(|e| TestCaseError::fail(format!("valid scene refused: {e}")))
}

fn all_finite64(xs: &[f64]) -> bool {
    xs.iter().all(|x| x.is_finite())
}
fn all_finite32(xs: &[f32]) -> bool {
    xs.iter().all(|x| x.is_finite())
}

/// The invariants every state must satisfy.
fn check(sim: &Simulation, step: usize) -> Result<(), TestCaseError> {
    for (name, heap) in [
        ("pan", sim.pan()),
        ("plate", sim.plate()),
        ("counter", sim.counter()),
    ] {
        prop_assert!(
            all_finite64(&heap.height_m),
            "step {step}: {name} height not finite"
        );
        prop_assert!(
            heap.height_m.iter().all(|&f| f >= 0.0),
            "step {step}: negative {name} height {}",
            heap.height_m.iter().copied().fold(0.0, f64::min)
        );
        prop_assert!(
            all_finite32(&heap.mesh_height_m),
            "step {step}: {name} mesh not finite"
        );
        prop_assert!(
            heap.mesh_height_m.iter().all(|&m| m >= 0.0),
            "step {step}: {name} mesh < 0"
        );
        prop_assert!(
            all_finite32(&heap.ep_particles),
            "step {step}: {name} particle not finite"
        );
    }
    let carry = &sim.pan().spill_carry_m3;
    prop_assert!(
        all_finite64(carry) && carry.iter().all(|&c| c >= 0.0),
        "step {step}: carry {carry:?}"
    );
    prop_assert!(
        all_finite32(&sim.free_fall().render),
        "step {step}: free-fall particle not finite"
    );
    prop_assert!(
        sim.free_fall()
            .particles
            .iter()
            .all(|p| p.volume_m3.is_finite() && p.volume_m3 >= 0.0),
        "step {step}: free-fall particle volume"
    );
    let v = sim.volumes();
    let parts = [v.initial_m3, v.pan_m3, v.air_m3, v.plate_m3, v.counter_m3];
    prop_assert!(
        all_finite64(&parts) && parts.iter().all(|&x| x >= 0.0),
        "step {step}: {v:?}"
    );
    prop_assert!(
        v.closure_rel_error() <= 1e-9,
        "step {step}: closure {} ({v:?})",
        v.closure_rel_error()
    );
    let st = sim.stats();
    prop_assert!(
        all_finite64(&[
            st.semi_major_m,
            st.surface_height_m,
            st.wall_share,
            st.slide_speed_m_s,
            st.centroid_shift_m,
            st.tilt_rad,
            st.spilled_m3
        ]),
        "step {step}: stats {st:?}"
    );
    Ok(())
}

/// Everything observable about a simulation, bit for bit.
fn snapshot(sim: &Simulation) -> Vec<u64> {
    let mut out = Vec::new();
    for heap in [sim.pan(), sim.plate(), sim.counter()] {
        out.extend(heap.height_m.iter().map(|x| x.to_bits()));
        out.extend(heap.previous_height_m.iter().map(|x| x.to_bits()));
        out.extend(heap.mesh_height_m.iter().map(|x| x.to_bits() as u64));
        out.extend(heap.ep_particles.iter().map(|x| x.to_bits() as u64));
        out.extend(heap.drawn.iter().map(|&d| d as u64));
    }
    out.extend(sim.pan().spill_carry_m3.iter().map(|x| x.to_bits()));
    out.extend(sim.free_fall().render.iter().map(|x| x.to_bits() as u64));
    let v = sim.volumes();
    out.extend([v.initial_m3, v.pan_m3, v.air_m3, v.plate_m3, v.counter_m3].map(f64::to_bits));
    out.push(sim.step_count());
    out.push(sim.time_s().to_bits());
    let m = sim.motion();
    out.extend(m.pose.position_m.to_array().map(f64::to_bits));
    out.extend(m.pose.orientation.to_array().map(f64::to_bits));
    out.extend(m.velocity_world_m_s.to_array().map(f64::to_bits));
    out
}

proptest! {
    #![proptest_config(config(24))]

    /// No NaN, no negative height, closed volume, carry ≥ 0 — at every step of a random
    /// smooth motion of a random serving in a random convex container.
    #[test]
    fn random_scenes_stay_finite_non_negative_and_closed(sc in scene(300)) {
        let mut sim = build(&sc)?;
        check(&sim, 0)?;
        let mut t = 0.0;
        for (k, &dt) in sc.dts.iter().enumerate() {
            t += dt;
            let r = sim.step(dt, sc.motion.pose(t));
            prop_assert!(r.is_ok(), "step {k}: valid step refused: {:?}", r.err());
            check(&sim, k + 1)?;
        }
    }

    /// Square lattices (thesis 2.2) put every point on the floor of any convex container.
    #[test]
    fn square_lattice_points_lie_on_the_floor(f in floor(), h in 0.01f64..0.03) {
        let c = Container::new(&f, 0.05).unwrap();
        let l = chahan::Lattice::new(&c, LatticeSpec::Square { spacing_m: h }).unwrap();
        let worst = l.edge_distance_m.iter().copied().fold(f64::MAX, f64::min);
        prop_assert!(worst >= 0.0, "a point lies {} m outside the floor", -worst);
        prop_assert!((l.cell_area_m2 * l.len() as f64 - c.area_m2()).abs() <= 1e-12);
    }
}

/// A bad call must fail and leave the state bit-identical; a clone taken before it must then
/// step on exactly as the original does.
fn refused(
    sim: &mut Simulation,
    what: &str,
    call: impl FnOnce(&mut Simulation) -> bool,
) -> Result<(), TestCaseError> {
    let before = snapshot(sim);
    let twin = sim.clone();
    prop_assert!(call(sim), "{what} was accepted");
    prop_assert_eq!(snapshot(sim), before.clone(), "{} changed the state", what);
    let pose = sim.motion().pose;
    let (mut a, mut b) = (sim.clone(), twin);
    a.step(1.0 / 120.0, pose).unwrap();
    b.step(1.0 / 120.0, pose).unwrap();
    prop_assert_eq!(
        snapshot(&a),
        snapshot(&b),
        "{} left hidden state behind",
        what
    );
    Ok(())
}

proptest! {
    #![proptest_config(config(12))]

    /// `step`, `teleport` and `set_pan_heights` refuse bad input with an error and change
    /// nothing, in whatever state a random motion left the simulation.
    #[test]
    fn bad_input_is_refused_and_changes_nothing(sc in scene(120)) {
        let mut sim = build(&sc)?;
        let mut t = 0.0;
        for &dt in &sc.dts {
            t += dt;
            sim.step(dt, sc.motion.pose(t)).unwrap();
        }
        let good = sim.motion().pose;
        let nan = f64::NAN;
        for dt in [nan, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.01, 0.5] {
            refused(&mut sim, &format!("step(dt = {dt})"), |s| s.step(dt, good).is_err())?;
        }
        let bad_poses = [
            ("NaN position", PanPose::new(Vec3::new(nan, 0.15, 0.0), good.orientation)),
            ("infinite position", PanPose::new(Vec3::new(0.0, f64::INFINITY, 0.0), good.orientation)),
            ("position 5 km away", PanPose::new(Vec3::new(5000.0, 0.0, 0.0), good.orientation)),
            ("NaN orientation", PanPose::new(good.position_m, Quat { x: nan, ..good.orientation })),
            ("zero quaternion", PanPose::new(good.position_m, Quat { x: 0.0, y: 0.0, z: 0.0, w: 0.0 })),
            ("quaternion of norm 3", PanPose::new(good.position_m, Quat { x: 0.0, y: 0.0, z: 0.0, w: 3.0 })),
        ];
        for (name, pose) in bad_poses {
            refused(&mut sim, &format!("step with {name}"), |s| s.step(1.0 / 60.0, pose).is_err())?;
            refused(&mut sim, &format!("teleport to {name}"), |s| s.teleport(pose).is_err())?;
        }
        let n = sim.pan().lattice.len();
        let mut with_nan = vec![0.01; n];
        with_nan[n / 2] = nan;
        let mut negative = vec![0.01; n];
        negative[0] = -1e-3;
        for (name, h) in [("a NaN height", with_nan), ("a negative height", negative), ("too few heights", vec![0.01; n - 1])] {
            refused(&mut sim, &format!("set_pan_heights with {name}"), |s| s.set_pan_heights(&h).is_err())?;
        }
    }
}

/// Thesis 2.2: lattice points lie on the container floor. The ring lattice is centred on the
/// pan-local origin but sized by `Container::inradius_m()`, the inradius about the vertex
/// centroid; for a convex floor whose vertex centroid is not the origin its outer rings
/// leave the floor.
#[test]
fn ring_lattice_points_lie_on_the_floor() {
    let verts = [
        [0.25, 0.0],
        [0.1, 0.2],
        [-0.08, 0.05],
        [-0.08, -0.05],
        [0.1, -0.2],
    ];
    let c = Container::new(&verts, 0.05).unwrap();
    let l = chahan::Lattice::new(&c, LatticeSpec::Ring { rings: 6 }).unwrap();
    let outside = l.edge_distance_m.iter().filter(|&&d| d < 0.0).count();
    let worst = l.edge_distance_m.iter().copied().fold(f64::MAX, f64::min);
    assert_eq!(
        outside,
        0,
        "{outside} of {} points outside the floor (worst {worst:.4} m)",
        l.len()
    );
}
