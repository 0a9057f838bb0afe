//! Repose collapse (extension; thesis chapter 5, model.md §7.2): no slope of the rice surface
//! may stand steeper than `tan θ` against the effective horizontal — the plane normal to the
//! force per unit mass (gravity minus the pan's acceleration) in the pan frame. Material above
//! that slope moves downhill to the neighbouring point, pair by pair, conserving volume
//! exactly (what one point loses its neighbour gains), as in heightfield sand (Sumner et al.
//! 1999). The step runs [`flow`]: the avalanche has a speed, so rice far from rest takes time
//! to come to rest, at a fixed cost per step. [`collapse`] (Gauss–Seidel sweeps to
//! convergence) remains to put a state at rest at once, e.g. to prepare a benchmark window.

use crate::base::math::Vec3;
pub use crate::base::params::FlowRate;
use crate::heightfield::heap::{transfer, Fields, HEIGHT_EPSILON_M};
use crate::heightfield::lattice::Lattice;

/// Outcome of one collapse.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CollapseStats {
    pub sweeps: u32,
    /// Of those, the sweeps actually run: once a sweep moves nothing, the rest would repeat
    /// it exactly and are skipped (they still count in `sweeps`).
    pub sweeps_run: u32,
    /// Largest remaining excess height over the slope limit, m.
    pub residual_m: f64,
    /// Volume moved between points, m³.
    pub moved_m3: f64,
    /// Of that, volume the pile limit sent back from the wall, m³.
    pub pile_moved_m3: f64,
}

/// While the group is pushed along `direction` (pan frame, unit), the push may not pile the
/// rice up towards the wall ahead more steeply than `slope` (rise of `f` per metre along the
/// push) — the wall has stopped it there — nor steepen a rise that `before_m` (the heights
/// before the push) already had.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PileLimit<'a> {
    pub direction: [f64; 2],
    pub slope: f64,
    pub before_m: &'a [f64],
}

/// The spill boundary `K` (3.9) as a lip: rice the collapse moves above a point's `K` leaves
/// over it at once, into `spilled_m3[i]`, so that an avalanche pours out over the rim instead
/// of first piling up against the wall (model.md §7.4: the spill takes only what stands above
/// `K` once the slope limit has done its work, within the step).
pub struct Overflow<'a> {
    pub boundary_m: &'a [f64],
    pub spilled_m3: &'a mut [f64],
    pub cell_area_m2: f64,
}

/// Relaxation of a pair per pass, times the larger degree of its two points: a pass moves at
/// most `min(1, PAIR_RELAXATION / degree)` of the height that would put the pair at `θ`. Plain
/// Jacobi relaxation of a graph Laplacian is monotone up to `2 / degree`; the excess of a
/// slope steeper than `θ` is one-sided (an overshoot leaves a slope below `θ`, which stays),
/// and 6 (the whole excess on the hexagonal ring lattices, ¾ of it on square ones) measured
/// cones and wall piles at `θ` to within 1° where `2` still stood 1–2° steep after 3 s
/// (the slope's excess diffuses out three times slower).
const PAIR_RELAXATION: f64 = 6.0;

/// Buffers the flow reuses between steps (one per lattice), so a step allocates nothing.
#[derive(Clone, Debug, Default)]
pub struct FlowScratch {
    /// Signed move per pair this pass, m of height (+: from `i` to `j`).
    flux_m: Vec<f64>,
    /// Per point: the outflow it is asked for, then the factor that limits it to its height.
    out_m: Vec<f64>,
    /// `min(1, PAIR_RELAXATION / max(degree_i, degree_j))` per pair: the largest share of a
    /// pair's excess one pass may move (see [`flow`]).
    cap: Vec<f64>,
    /// Per point under a [`Ceiling`]: the inflow it is offered, then the factor that limits
    /// it to the room below the ceiling.
    in_m: Vec<f64>,
    /// Heights at the start of a pass, m, where fields ride on the rice (each pair's move
    /// carries its share of what its source held then).
    start_m: Vec<f64>,
    /// The pass's moves as applied, in pair order, where fields ride on the rice: (from, to,
    /// height m), only the pairs that moved (most do not, and the fields' pass need not visit
    /// them).
    moves: Vec<(u32, u32, f64)>,
    /// Points the lip poured from in the last pass, where fields ride on the rice: with the
    /// last pass's moves, the only points whose heights and fields a pass changed, so the
    /// next pass updates `start_m` and tidies the fields there alone.
    poured: Vec<u32>,
}

/// A solid over part of the lattice that the rice may not flow into — a cooking tool in the
/// pan (`tool.rs`): at each point it covers, the lowest point of the tool above the floor
/// (`f64::INFINITY` where it covers nothing), m along the body's normal. The flow fills a
/// covered point only up to that height, so rice never runs into the tool, nor through a
/// blade's band of points from one side to the other: the tool is a wall to the avalanche,
/// as the pan's wall is (no flux across it). Rice already under it may flow out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ceiling<'a> {
    pub height_m: &'a [f64],
}

impl FlowScratch {
    fn prepare(&mut self, lattice: &Lattice) {
        let (n, m) = (lattice.len(), lattice.pairs.len());
        if self.cap.len() == m && self.out_m.len() == n {
            return;
        }
        self.flux_m = vec![0.0; m];
        self.out_m = vec![0.0; n];
        self.in_m = vec![0.0; n];
        let degree =
            |i: usize| (lattice.neighbour_start[i + 1] - lattice.neighbour_start[i]) as f64;
        self.cap = lattice
            .pairs
            .iter()
            .map(|&[i, j]| {
                let d = degree(i as usize).max(degree(j as usize)).max(2.0);
                (PAIR_RELAXATION / d).min(1.0)
            })
            .collect();
    }
}

/// The repose collapse as a flow with a rate (issue 8): each pass computes, from the same
/// heights (Jacobi, so the result does not depend on the order of the pairs, and the pairs can
/// be split over threads or SIMD lanes with the same bits), a move per neighbour pair whose
/// segment stands steeper than `θ` to the effective horizontal, then limits every point's
/// outflow to the rice it holds, then applies all moves (what one point loses its neighbour
/// gains: volume-exact). The move of a pair is the smaller of
///
/// * the **flux of the flowing layer**: a surface layer of depth `h_f = min(f_from,
///   depth_m)` moving downhill at the depth-averaged speed `u` carries `u h_f` per metre of
///   width, so in a pass of `Δt` the upper point loses `u Δt / d · h_f` of height. The speed is
///   that of a dense granular surface flow (Pouliquen 1999, "Scaling laws in granular flows
///   down rough inclined planes", Phys. Fluids 11: `ū/√(g h) = β h / h_stop(θ)`, β ≈ 0.136;
///   GDR MiDi 2004, "On dense granular flows", Eur. Phys. J. E 14, for the Bagnold profile,
///   depth-averaged `ū = (2/5) I √(g cos ζ) h^{3/2} / d`; Jop, Forterre & Pouliquen 2006, "A
///   constitutive law for dense granular flows", Nature 441, for μ(I) that stops the flow at
///   `tan θ`); see `Params::avalanche_speed_m_s` for the value; and
/// * a **share of the excess** `cap · δ*`, `δ*` the move that puts the pair exactly at `θ`,
///   `cap = min(1, 6 / max(deg_i, deg_j))` ([`PAIR_RELAXATION`]), so the flow stops at `θ`.
///
/// With the rate, a pile far from rest takes time to come to rest (an avalanche has a speed),
/// and a step costs `ceil(dt · pass_rate_hz)` passes however far from rest the pile is.
/// The push's pile limit is the wall's reaction, not an avalanche: it acts at once, first
/// ([`pile_limit`]). The spill boundary is a lip: after each pass whatever stands above a
/// point's `K` pours over it into `spilled_m3` (the avalanche runs on over the rim instead of
/// piling against the wall). A [`Ceiling`] (the tool) limits every point's inflow to the room
/// under it, after the outflow limit, the same way (each move scaled by both factors, so the
/// moves stay pairwise and the volume exact).
pub fn flow(
    rice: Rice<'_>,
    slope: Slope,
    rate: FlowRate,
    bounds: Bounds<'_>,
    scratch: &mut FlowScratch,
) -> CollapseStats {
    let Rice {
        lattice,
        height_m,
        fields,
    } = rice;
    let Bounds {
        pile,
        max_pile_sweeps,
        mut overflow,
        ceiling,
    } = bounds;
    let mut stats = CollapseStats::default();
    let Some(g) = effective_down(slope.force) else {
        return stats;
    };
    scratch.prepare(lattice);
    if let Some(pl) = pile {
        let sweeps = PileSweeps {
            tolerance_m: slope.tolerance_m,
            max_sweeps: max_pile_sweeps,
            ceiling,
        };
        stats = pile_first(lattice, height_m, fields, pl, sweeps);
    }
    let passes = pass_count(rate);
    let geometry = PassGeometry::new(g, slope, rate, passes);
    let area = lattice.cell_area_m2;
    let carries_fields = fields.count() > 0;
    for pass in 0..passes {
        // 1. Every pair's move, from the heights at the start of the pass.
        let worst = pair_moves(lattice, height_m, &geometry, scratch);
        // 2. No point gives more than it holds: scale its outflows to its height.
        for (o, &h) in scratch.out_m.iter_mut().zip(height_m.iter()) {
            *o = if *o > h { h / *o } else { 1.0 };
        }
        // 2b. No point under the tool takes more than the room below it.
        if let Some(cl) = ceiling {
            limit_inflow(lattice, height_m, cl, scratch);
        }
        // 3. Apply (each pair's move leaves one point and reaches the other).
        let fields_pass = carries_fields.then_some(pass == 0);
        let moved = apply_moves(lattice, height_m, ceiling.is_some(), fields_pass, scratch);
        let any = moved.is_some();
        // The fields ride on the pass: each point gives its top, what arrives lands on top.
        if carries_fields {
            if any {
                fields.apply_pass(&scratch.moves, &scratch.start_m);
            }
            tidy_fields(fields, height_m, pass == 0, scratch);
        }
        // 4. The lip: what now stands above K pours over it.
        if let Some(o) = overflow.as_mut() {
            if any {
                let poured = carries_fields.then_some(&mut scratch.poured);
                pour_over_lip(height_m, fields, o, area, poured);
            }
        }
        stats.sweeps = pass + 1;
        stats.moved_m3 += moved.unwrap_or(0.0) * area;
        stats.residual_m = stats.residual_m.max(worst);
        if !any {
            // Nothing moved: every further pass would find the same heights (skip them).
            stats.sweeps = passes;
            break;
        }
        stats.sweeps_run = pass + 1;
    }
    stats
}

/// The push's pile limit run first in [`flow`]: what it moved and left, as the flow's
/// statistics start.
fn pile_first(
    lattice: &Lattice,
    height_m: &mut [f64],
    fields: &mut Fields,
    pl: PileLimit<'_>,
    sweeps: PileSweeps<'_>,
) -> CollapseStats {
    let (moved, worst) = pile_limit(lattice, height_m, fields, pl, sweeps);
    let pile_moved_m3 = moved * lattice.cell_area_m2;
    CollapseStats {
        pile_moved_m3,
        moved_m3: pile_moved_m3,
        residual_m: worst,
        ..Default::default()
    }
}

/// The rice a relaxation moves: a lattice's heights (m, one per point) and the fields that
/// ride on them.
#[derive(Debug)]
pub struct Rice<'a> {
    pub lattice: &'a Lattice,
    pub height_m: &'a mut [f64],
    pub fields: &'a mut Fields,
}

impl<'a> Rice<'a> {
    /// Heights on `lattice` with no fields riding on them (the tests' and the bench's bare rice).
    pub fn bare(lattice: &'a Lattice, height_m: &'a mut [f64], fields: &'a mut Fields) -> Self {
        Rice {
            lattice,
            height_m,
            fields,
        }
    }
}

/// The slope limit a relaxation enforces: no segment steeper than `repose_angle_rad` to the
/// plane normal to `force` (force per unit mass, pan frame, m/s²), to within `tolerance_m` of
/// height.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slope {
    pub force: Vec3,
    pub repose_angle_rad: f64,
    pub tolerance_m: f64,
}

/// What else bounds the flow this step (nothing, by default): the push's pile limit (run
/// first, at most `max_pile_sweeps` sweeps), the spill boundary's lip and the tool's ceiling.
#[derive(Default)]
pub struct Bounds<'a> {
    pub pile: Option<PileLimit<'a>>,
    pub max_pile_sweeps: u32,
    pub overflow: Option<Overflow<'a>>,
    pub ceiling: Option<Ceiling<'a>>,
}

/// The effective "down" (unit, pan frame) of the force per unit mass, or `None` where the
/// relaxations do nothing: no force, or the pan on its side or upside down (the floor carries
/// under 5 % of the force; the spill boundary empties it).
fn effective_down(force: Vec3) -> Option<Vec3> {
    let f_len = force.length();
    if f_len <= 0.0 {
        return None;
    }
    let g = force * (1.0 / f_len);
    if -g.y < 0.05 {
        return None;
    }
    Some(g)
}

/// Passes a step of the flow runs: `ceil(dt · pass_rate_hz)`, at least 1, at most
/// `max_passes`.
fn pass_count(rate: FlowRate) -> u32 {
    let p = libm::ceil(rate.dt_s * rate.pass_rate_hz);
    if p >= rate.max_passes as f64 {
        rate.max_passes
    } else if p >= 1.0 {
        p as u32
    } else {
        1
    }
}

/// What every pair of a pass is judged by: the effective down and its vertical part, the
/// slope limit, and how far the flowing layer moves in a pass.
struct PassGeometry {
    /// Effective down, unit, pan frame.
    g: Vec3,
    /// `g.y` (< 0): a metre of height is `−c` metres of elevation.
    c: f64,
    /// `(−c).max(0.05)`, for the fallback root.
    rise: f64,
    /// `sin² θ`.
    sin2: f64,
    tolerance_m: f64,
    /// How far the flowing layer moves in a pass, m.
    travel_m: f64,
    /// Depth of the flowing layer, m.
    depth_m: f64,
}

impl PassGeometry {
    /// The slope limit alone (the collapse moves no flowing layer).
    fn of_slope(g: Vec3, slope: Slope) -> Self {
        let sin = libm::sin(slope.repose_angle_rad);
        let c = g.y;
        PassGeometry {
            g,
            c,
            rise: if -c > 0.05 { -c } else { 0.05 },
            sin2: sin * sin,
            tolerance_m: slope.tolerance_m,
            travel_m: 0.0,
            depth_m: 0.0,
        }
    }

    /// The flow's: the slope limit, and the layer's travel in each of `passes` passes.
    fn new(g: Vec3, slope: Slope, rate: FlowRate, passes: u32) -> Self {
        let dt_pass = rate.dt_s / passes as f64;
        PassGeometry {
            travel_m: rate.speed_m_s * dt_pass,
            depth_m: rate.depth_m,
            ..Self::of_slope(g, slope)
        }
    }
}

/// Step 1 of a pass: every pair's move (`flux_m`, + from `i` to `j`) from the heights at the
/// start of the pass, and every point's asked-for outflow (`out_m`). Returns the largest
/// excess over the slope limit, m.
fn pair_moves(
    lattice: &Lattice,
    height_m: &[f64],
    pg: &PassGeometry,
    scratch: &mut FlowScratch,
) -> f64 {
    let FlowScratch {
        flux_m, out_m, cap, ..
    } = scratch;
    // In registers for the loop.
    let (g, c, rise, sin2, tolerance_m) = (pg.g, pg.c, pg.rise, pg.sin2, pg.tolerance_m);
    let (travel_m, depth_m) = (pg.travel_m, pg.depth_m);
    let mut worst = 0.0f64;
    out_m.iter_mut().for_each(|o| *o = 0.0);
    for (k, &[i, j]) in lattice.pairs.iter().enumerate() {
        let (i, j) = (i as usize, j as usize);
        let [dx, dz] = lattice.pair_offset[k];
        let (hi, hj) = (height_m[i], height_m[j]);
        let mut m = 0.0; // + from i to j
        let a = dx * g.x + dz * g.z;
        let d2 = dx * dx + dz * dz;
        let u = hj - hi;
        let drop = a + c * u; // e_i − e_j
        let excess = drop * drop - sin2 * (d2 + u * u);
        let (from_h, sign) = if drop > 0.0 { (hi, 1.0) } else { (hj, -1.0) };
        // Bare floor steeper than θ has nothing to move: test that before the square root.
        if excess > 0.0 && from_h > 0.0 {
            // sqrt is exact in IEEE 754: the same bits natively and in WebAssembly.
            let over = drop.abs() - (sin2 * (d2 + u * u)).sqrt();
            if over > tolerance_m * 0.5 {
                worst = larger(worst, over);
                let u_target =
                    limit_root(a, c, sin2, d2, u, sign).unwrap_or_else(|| u + sign * over / rise);
                // δ*: the pair at θ.
                let to_rest = 0.5 * (u_target - u) * sign;
                // The layer moves as a whole: a point thinner than what a pass carries
                // empties (its outflow is limited to its height below), so a film on a
                // floor steeper than θ slides off instead of thinning for ever.
                let carried = travel_m / d2.sqrt() * depth_m;
                let share = cap[k] * to_rest;
                let delta = if carried < share { carried } else { share };
                if delta > 0.0 {
                    m += sign * delta;
                }
            }
        }
        flux_m[k] = m;
        if m > 0.0 {
            out_m[i] += m;
        } else if m < 0.0 {
            out_m[j] -= m;
        }
    }
    worst
}

/// Step 2b of a pass: every point under the tool's ceiling takes no more than the room
/// below it (`in_m` becomes the factor that limits its inflow).
fn limit_inflow(lattice: &Lattice, height_m: &[f64], cl: Ceiling<'_>, scratch: &mut FlowScratch) {
    let FlowScratch {
        flux_m,
        out_m,
        in_m,
        ..
    } = scratch;
    in_m.iter_mut().for_each(|v| *v = 0.0);
    for (k, &[i, j]) in lattice.pairs.iter().enumerate() {
        let m = flux_m[k];
        let (i, j) = (i as usize, j as usize);
        if m > 0.0 && cl.height_m[j] < f64::INFINITY {
            in_m[j] += m * out_m[i];
        } else if m < 0.0 && cl.height_m[i] < f64::INFINITY {
            in_m[i] -= m * out_m[j];
        }
    }
    for ((v, &h), &top) in in_m.iter_mut().zip(height_m.iter()).zip(cl.height_m) {
        let room = non_negative(top - h);
        *v = if *v > room { room / *v } else { 1.0 };
    }
}

/// The fields emptied where the rice is, and all floor layer where the column is thinner
/// than it (`Fields::drop_where_empty`): over every point in a flow's first pass (other
/// stages ran before it), then only where the last pass moved rice or poured it over the lip
/// (elsewhere nothing changed since they were last tidied).
fn tidy_fields(fields: &mut Fields, height_m: &[f64], first_pass: bool, scratch: &mut FlowScratch) {
    if first_pass {
        fields.drop_where_empty(height_m);
    } else {
        let touched = scratch.moves.iter().flat_map(|&(from, to, _)| [from, to]);
        fields.drop_where_empty_at(height_m, touched.chain(scratch.poured.iter().copied()));
    }
    scratch.poured.clear();
}

/// Step 3 of a pass: applies every pair's move, scaled by its source's outflow limit (and
/// its target's inflow limit under a ceiling); where fields ride on the rice, keeps the
/// heights before and the moves as applied for their pass (`fields_pass`: `Some(first pass)`;
/// after the first, the heights before change only where the last pass moved or poured rice).
/// A point that gave all it held is left empty. Returns the height moved (m), or `None` where
/// nothing moved.
fn apply_moves(
    lattice: &Lattice,
    height_m: &mut [f64],
    under_ceiling: bool,
    fields_pass: Option<bool>,
    scratch: &mut FlowScratch,
) -> Option<f64> {
    let FlowScratch {
        flux_m,
        out_m,
        in_m,
        start_m,
        moves,
        poured,
        ..
    } = scratch;
    let carries_fields = fields_pass.is_some();
    match fields_pass {
        Some(true) => {
            start_m.clear();
            start_m.extend_from_slice(height_m);
        }
        Some(false) => {
            for &(from, to, _) in moves.iter() {
                start_m[from as usize] = height_m[from as usize];
                start_m[to as usize] = height_m[to as usize];
            }
            for &i in poured.iter() {
                start_m[i as usize] = height_m[i as usize];
            }
        }
        None => {}
    }
    if carries_fields {
        moves.clear();
    }
    let mut moved = 0.0;
    let mut any = false;
    for (k, &[i, j]) in lattice.pairs.iter().enumerate() {
        let m = flux_m[k];
        if m == 0.0 {
            continue;
        }
        let (i, j) = (i as usize, j as usize);
        let mut m = if m > 0.0 { m * out_m[i] } else { m * out_m[j] };
        if under_ceiling {
            m *= if m > 0.0 { in_m[j] } else { in_m[i] };
        }
        // The move as applied, for the fields' pass.
        flux_m[k] = m;
        if carries_fields {
            if m > 0.0 {
                moves.push((i as u32, j as u32, m));
            } else if m < 0.0 {
                moves.push((j as u32, i as u32, -m));
            }
        }
        height_m[i] -= m;
        height_m[j] += m;
        moved += m.abs();
        any = true;
    }
    // A point that gave all it held is empty: the products `m · h / out` sum to its
    // height only to rounding, so what is left is a few ulps of it (or below zero).
    for (h, &o) in height_m.iter_mut().zip(out_m.iter()) {
        if o < 1.0 && *h < HEIGHT_EPSILON_M {
            *h = 0.0;
        }
    }
    any.then_some(moved)
}

/// Step 4 of a pass, the lip: what now stands above a point's `K` pours over it into the
/// overflow (and its fields into the carry); the points it poured from into `poured`, where
/// fields ride on the rice.
fn pour_over_lip(
    height_m: &mut [f64],
    fields: &mut Fields,
    o: &mut Overflow<'_>,
    area: f64,
    mut poured: Option<&mut Vec<u32>>,
) {
    for (i, h) in height_m.iter_mut().enumerate() {
        let k = non_negative(o.boundary_m[i]);
        if *h > k {
            if let Some(p) = poured.as_mut() {
                p.push(i as u32);
            }
            // Poured into the carry (the caller adds `spilled_m3` to it).
            fields.spill_top_into(i, *h, i, *h - k, area);
            o.spilled_m3[i] += (*h - k) * area;
            *h = k;
        }
    }
}

/// How the pile limit sweeps: to within `tolerance_m` of height, at most `max_sweeps`
/// sweeps, the rice sent back stopping at the tool's `ceiling`.
#[derive(Clone, Copy, Debug)]
pub struct PileSweeps<'a> {
    pub tolerance_m: f64,
    pub max_sweeps: u32,
    pub ceiling: Option<Ceiling<'a>>,
}

/// The push's pile limit as a stage of its own (the step runs it before [`flow`], so that a
/// step whose push the wall holds skips the flow on heights it then undoes): `max_sweeps`
/// alternating Gauss–Seidel sweeps at most (`Params::pile_limit_sweeps`, a fixed cost per
/// step), under the same guards as the flow (no force, or the pan on its side: nothing).
/// Returns the volume sent back (m³) and the largest excess left (m).
pub fn limit_pile(
    rice: Rice<'_>,
    force: Vec3,
    pile: PileLimit<'_>,
    sweeps: PileSweeps<'_>,
) -> (f64, f64) {
    if effective_down(force).is_none() {
        return (0.0, 0.0); // as in `flow`: no down, or the pan on its side
    }
    let (moved, worst) = pile_limit(rice.lattice, rice.height_m, rice.fields, pile, sweeps);
    (moved * rice.lattice.cell_area_m2, worst)
}

/// The pile limit (at most `max_sweeps` alternating Gauss–Seidel sweeps): the wall stops the
/// pushed rice at once, so a pushed group does not pile up towards the wall ahead more
/// steeply than the limit. Returns the height moved (m) and the largest excess left (m). The
/// rice sent back stops at the tool's [`Ceiling`].
fn pile_limit(
    lattice: &Lattice,
    height_m: &mut [f64],
    fields: &mut Fields,
    pl: PileLimit<'_>,
    sweeps: PileSweeps<'_>,
) -> (f64, f64) {
    let PileSweeps {
        tolerance_m,
        max_sweeps,
        ceiling,
    } = sweeps;
    let mut moved = 0.0;
    let mut worst = 0.0f64;
    let n = lattice.pairs.len();
    for sweep in 0..max_sweeps {
        worst = 0.0;
        let mut changed = false;
        let forward = sweep % 2 == 0;
        for k in 0..n {
            let k = if forward { k } else { n - 1 - k };
            // As `PileLimit::back_and_front`, written out: this loop is hot.
            let [i, j] = lattice.pairs[k];
            let (i, j) = (i as usize, j as usize);
            let [dx, dz] = lattice.pair_offset[k];
            let ahead = dx * pl.direction[0] + dz * pl.direction[1];
            let (back, front, dist) = if ahead >= 0.0 {
                (i, j, ahead)
            } else {
                (j, i, -ahead)
            };
            let had = pl.before_m[front] - pl.before_m[back];
            let over = height_m[front] - height_m[back] - larger(had, pl.slope * dist);
            if over > tolerance_m * 0.5 {
                let mut delta = smaller(0.5 * over, height_m[front]);
                if let Some(cl) = ceiling {
                    delta = smaller(delta, non_negative(cl.height_m[back] - height_m[back]));
                }
                transfer(height_m, fields, front, back, delta);
                moved += delta;
                worst = larger(worst, over);
                changed |= delta != 0.0;
            }
        }
        // A sweep that moved nothing would repeat itself exactly (a pair held at the limit by
        // an empty front or a full ceiling still counts in `worst`): stop.
        if worst <= tolerance_m || !changed {
            break;
        }
    }
    (moved, worst)
}

impl PileLimit<'_> {
    /// Pair `k`'s points behind and ahead along the push, and how far apart they are along
    /// it, m.
    #[inline]
    fn back_and_front(&self, lattice: &Lattice, k: usize) -> (usize, usize, f64) {
        let [i, j] = lattice.pairs[k];
        let (i, j) = (i as usize, j as usize);
        let [dx, dz] = lattice.pair_offset[k];
        let ahead = dx * self.direction[0] + dz * self.direction[1];
        if ahead >= 0.0 {
            (i, j, ahead)
        } else {
            (j, i, -ahead)
        }
    }
}

/// One Gauss–Seidel sweep's running figures in [`collapse`].
#[derive(Default)]
struct SweepTally {
    /// Largest excess over a limit seen, m.
    worst: f64,
    /// Height moved, m, and of it the pile limit's.
    moved: f64,
    pile_moved: f64,
    /// Whether the sweep wrote any height.
    changed: bool,
}

/// Relaxes `height_m` so that between neighbours `|e_i − e_j| ≤ tan θ · h_ij`, with
/// `e = −ĝ · (x, f, z)` the elevation along the effective vertical and `h_ij` their
/// horizontal separation (`slope.force`: the force per unit mass in the pan frame, m/s²).
pub fn collapse(
    rice: Rice<'_>,
    slope: Slope,
    max_sweeps: u32,
    pile: Option<PileLimit<'_>>,
    mut overflow: Option<Overflow<'_>>,
) -> CollapseStats {
    let Rice {
        lattice,
        height_m,
        fields,
    } = rice;
    let mut stats = CollapseStats::default();
    let Some(g) = effective_down(slope.force) else {
        return stats;
    };
    let pg = PassGeometry::of_slope(g, slope);
    for sweep in 0..max_sweeps {
        let mut tally = SweepTally::default();
        let forward = sweep % 2 == 0;
        let n = lattice.pairs.len();
        for k in 0..n {
            let k = if forward { k } else { n - 1 - k };
            if let Some(pl) = pile {
                pile_pair(
                    lattice,
                    height_m,
                    fields,
                    pl,
                    k,
                    slope.tolerance_m,
                    &mut tally,
                );
            }
            let mut rice = Rice {
                lattice,
                height_m: &mut *height_m,
                fields: &mut *fields,
            };
            relax_pair(&mut rice, &pg, k, overflow.as_mut(), &mut tally);
        }
        stats.sweeps = sweep + 1;
        stats.sweeps_run = sweep + 1;
        stats.moved_m3 += tally.moved * lattice.cell_area_m2;
        stats.pile_moved_m3 += tally.pile_moved * lattice.cell_area_m2;
        stats.residual_m = tally.worst;
        if tally.worst <= slope.tolerance_m {
            break;
        }
        if !tally.changed {
            // A sweep that wrote nothing leaves the heights as they were, so every further
            // sweep would repeat it exactly (same pairs, same heights, same `worst`, nothing
            // moved): skip them and report what they would have.
            stats.sweeps = max_sweeps;
            break;
        }
    }
    stats
}

/// [`collapse`]'s pile limit on pair `k`: the pan-frame rise towards the wall ahead,
/// `f_ahead − f_behind ≤ slope · distance` (or the rise the heights before the push had).
fn pile_pair(
    lattice: &Lattice,
    height_m: &mut [f64],
    fields: &mut Fields,
    pl: PileLimit<'_>,
    k: usize,
    tolerance_m: f64,
    tally: &mut SweepTally,
) {
    let (back, front, dist) = pl.back_and_front(lattice, k);
    let had = pl.before_m[front] - pl.before_m[back];
    let over = height_m[front] - height_m[back] - had.max(pl.slope * dist);
    if over > tolerance_m * 0.5 {
        let delta = (0.5 * over).min(height_m[front]);
        tally.changed = true;
        transfer(height_m, fields, front, back, delta);
        tally.moved += delta;
        tally.pile_moved += delta;
        if over > tally.worst {
            tally.worst = over;
        }
    }
}

/// [`collapse`]'s slope limit on pair `k`: the segment from point `i` to `j` relaxed to `θ`
/// at once, pouring over `to`'s lip what it cannot take.
fn relax_pair(
    rice: &mut Rice<'_>,
    pg: &PassGeometry,
    k: usize,
    overflow: Option<&mut Overflow<'_>>,
    tally: &mut SweepTally,
) {
    let height_m = &mut *rice.height_m;
    let [i, j] = rice.lattice.pairs[k];
    let (i, j) = (i as usize, j as usize);
    let [dx, dz] = rice.lattice.pair_offset[k];
    // Segment from surface point i to j: (dx, u, dz) with u = f_j − f_i. Its drop along
    // ĝ is a + c·u; it stands at θ when (a + c u)² = sin²θ (d² + u²).
    let (c, sin2) = (pg.c, pg.sin2);
    let a = dx * pg.g.x + dz * pg.g.z;
    let d2 = dx * dx + dz * dz;
    let u = height_m[j] - height_m[i];
    let drop = a + c * u; // e_i − e_j
    let excess = drop * drop - sin2 * (d2 + u * u);
    if excess <= 0.0 {
        return;
    }
    // Elevation excess over the slope limit, for the convergence test. (sqrt and abs
    // are exact in IEEE 754, so the instructions give libm's bits; WebAssembly has no
    // libm intrinsics on stable Rust and would run libm's software square root.)
    let over = drop.abs() - (sin2 * (d2 + u * u)).sqrt();
    if over <= pg.tolerance_m * 0.5 {
        return;
    }
    let (from, to, sign) = if drop > 0.0 {
        (i, j, 1.0)
    } else {
        (j, i, -1.0)
    };
    if height_m[from] <= 0.0 {
        // Bare floor steeper than θ: nothing to move, so it does not count against
        // convergence (past the angle of repose the tilted floor itself is that steep).
        return;
    }
    if over > tally.worst {
        tally.worst = over; // worst.max(over): both finite, over > 0
    }
    // Moving δ from `from` to `to` changes u by 2δ·sign; find the u' at the limit.
    let u_target = limit_root(a, c, sin2, d2, u, sign).unwrap_or_else(|| u + sign * over / pg.rise);
    let mut delta = (0.5 * (u_target - u) * sign).clamp(0.0, height_m[from]);
    if let Some(o) = overflow {
        let room = non_negative(non_negative(o.boundary_m[to]) - height_m[to]);
        if delta > room {
            tally.changed = true;
            // `to` fills up to its lip; what still stands too steep above `from` pours
            // over it: lower `from` alone (u moves by δ·sign) until the slope is at θ.
            transfer(height_m, rice.fields, from, to, room);
            tally.moved += room;
            let u1 = height_m[j] - height_m[i];
            let fallback = || u1 + sign * over / pg.rise;
            let target = limit_root(a, c, sin2, d2, u1, sign).unwrap_or_else(fallback);
            let pour = ((target - u1) * sign).clamp(0.0, height_m[from]);
            // Poured over `to`'s lip: it joins `to`'s carry (as `spilled_m3[to]`).
            rice.fields
                .spill_top_into(from, height_m[from], to, pour, o.cell_area_m2);
            height_m[from] -= pour;
            o.spilled_m3[to] += pour * o.cell_area_m2;
            tally.moved += pour;
            delta = 0.0;
        }
    }
    if delta <= 0.0 {
        return;
    }
    tally.changed = true;
    transfer(height_m, rice.fields, from, to, delta);
    tally.moved += delta;
}

/// `a.max(b)` and `a.min(b)` for the finite, never −0 values of the hot loops here: a
/// compare and select, which WebAssembly runs inline where `f64::max` / `f64::min` become
/// calls to `fmax` / `fmin` (once per pair and sweep in the pile limit). The same bits: the
/// two differ only for NaN or for +0 against −0.
#[inline]
fn larger(a: f64, b: f64) -> f64 {
    if a > b {
        a
    } else {
        b
    }
}

#[inline]
fn smaller(a: f64, b: f64) -> f64 {
    if a < b {
        a
    } else {
        b
    }
}

/// `x.max(0.0)` for the heights and boundaries here (never NaN, never −0): a compare, which
/// WebAssembly runs inline where `f64::max` becomes a call to `fmax`.
#[inline]
fn non_negative(x: f64) -> f64 {
    if x > 0.0 {
        x
    } else {
        0.0
    }
}

/// Lets rice that landed on a resting body (plate, counter) flow down to its angle of repose
/// under plain gravity, at the avalanche's rate, while anything there still moves: a body
/// sleeps (`heap.disturbed` false) once a step moved nothing, and wakes when rice lands
/// (`Heap::deposit`).
pub fn settle_landed(
    heap: &mut crate::heightfield::heap::Heap,
    params: &crate::base::params::Params,
    dt_s: f64,
    scratch: &mut FlowScratch,
) {
    if !heap.disturbed {
        return;
    }
    let down = Vec3::new(0.0, -params.gravity_m_s2, 0.0);
    let tol = params.collapse_tolerance_fraction * heap.lattice.spacing_m;
    let c = flow(
        Rice {
            lattice: &heap.lattice,
            height_m: &mut heap.height_m,
            fields: &mut heap.fields,
        },
        Slope {
            force: down,
            repose_angle_rad: heap
                .packed_repose_angle_rad
                .unwrap_or(params.repose_angle_rad),
            tolerance_m: tol,
        },
        params.flow_rate(dt_s),
        Bounds::default(),
        scratch,
    );
    heap.disturbed = c.moved_m3 > 0.0;
}

/// The height difference `u'` nearest to `u` on the side `sign` (u grows for +1) at which the
/// segment `(d, u')` stands exactly at the angle of repose: a root of
/// `(c² − sin²θ) u² + 2ac u + a² − sin²θ d² = 0` whose drop `a + c u'` keeps its sign.
fn limit_root(a: f64, c: f64, sin2: f64, d2: f64, u: f64, sign: f64) -> Option<f64> {
    let qa = c * c - sin2;
    let qb = 2.0 * a * c;
    let qc = a * a - sin2 * d2;
    let mut best: Option<f64> = None;
    let mut consider = |r: f64| {
        if (r - u) * sign > 0.0
            && (a + c * r) * sign >= 0.0
            && best.is_none_or(|b| (r - u).abs() < (b - u).abs())
        {
            best = Some(r);
        }
    };
    if qa.abs() < 1e-12 {
        if qb != 0.0 {
            consider(-qc / qb);
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            return None;
        }
        let sq = disc.sqrt(); // exact (IEEE 754): the bits of libm::sqrt
        let q = -0.5 * (qb + if qb >= 0.0 { sq } else { -sq });
        if q != 0.0 {
            consider(qc / q);
        }
        consider(q / qa);
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heightfield::container::Container;
    use crate::heightfield::lattice::LatticeSpec;

    #[test]
    fn pile_limit_holds_a_pushed_bank_while_the_floor_presses_and_not_with_the_pan_on_its_side() {
        let l = Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap();
        let before = vec![0.01; l.len()];
        // A bank pushed up towards +x, far steeper than the allowed rise of 0.2 per metre.
        let bank: Vec<f64> = l.x.iter().map(|&x| 0.01 + 0.3 * x.max(0.0)).collect();
        let pile = PileLimit {
            direction: [1.0, 0.0],
            slope: 0.2,
            before_m: &before,
        };
        let at = |deg: f64| {
            let t = f64::to_radians(deg);
            Vec3::new(9.81 * t.sin(), -9.81 * t.cos(), 0.0)
        };
        let mut h = bank.clone();
        let (moved, _) = limit_pile(
            Rice::bare(&l, &mut h, &mut Fields::default()),
            at(30.0),
            pile,
            PileSweeps {
                tolerance_m: 1e-6,
                max_sweeps: 12,
                ceiling: None,
            },
        );
        assert!(moved > 0.0);
        let (v0, v1): (f64, f64) = (bank.iter().sum(), h.iter().sum());
        assert!((v1 / v0 - 1.0).abs() < 1e-13, "volume {v0} -> {v1}");
        // At 88° the floor carries only cos 88° = 3.5 % of the weight (under 5 %): the pan is on
        // its side, the spill boundary empties it, and the wall holds nothing back. Nor with
        // no force at all.
        for force in [at(88.0), Vec3::new(0.0, 0.0, 0.0)] {
            let mut h = bank.clone();
            assert_eq!(
                limit_pile(
                    Rice::bare(&l, &mut h, &mut Fields::default()),
                    force,
                    pile,
                    PileSweeps {
                        tolerance_m: 1e-6,
                        max_sweeps: 12,
                        ceiling: None
                    }
                ),
                (0.0, 0.0)
            );
            assert_eq!(h, bank);
        }
    }

    #[test]
    fn collapse_conserves_volume_and_limits_every_slope() {
        let l = Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap();
        let mut h = vec![0.0; l.len()];
        h[0] = 0.5;
        let v0: f64 = h.iter().sum();
        let down = Vec3::new(0.0, -9.81, 0.0);
        let theta = 35f64.to_radians();
        let tol = 1e-6;
        for _ in 0..200 {
            collapse(
                Rice::bare(&l, &mut h, &mut Fields::default()),
                Slope {
                    force: down,
                    repose_angle_rad: theta,
                    tolerance_m: tol,
                },
                64,
                None,
                None,
            );
        }
        let v1: f64 = h.iter().sum();
        assert!((v1 / v0 - 1.0).abs() < 1e-13);
        for (k, &[i, j]) in l.pairs.iter().enumerate() {
            let [dx, dz] = l.pair_offset[k];
            let slope = (h[i as usize] - h[j as usize]).abs() / libm::hypot(dx, dz);
            assert!(
                slope <= theta.tan() + 2.0 * tol / libm::hypot(dx, dz) + 1e-9,
                "slope {slope}"
            );
        }
        assert!(h[0] < 0.5 * 0.2, "the column fell");
        assert!(h.iter().all(|&f| f >= 0.0));
    }

    /// The flow: volume to rounding, no height below zero, a fixed number of passes per step
    /// (ceil(dt · rate)), and a rate: in one 1/120 s step a 0.5 m column loses no more than
    /// its six neighbour pairs can carry, 6 · u Δt / d · flow depth; given 3 s it comes to
    /// rest with every pair within the tolerance of θ.
    #[test]
    fn flow_conserves_volume_takes_time_and_comes_to_rest_at_the_angle_of_repose() {
        let l = Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap();
        let mut h = vec![0.0; l.len()];
        h[0] = 0.5;
        let v0: f64 = h.iter().sum();
        let down = Vec3::new(0.0, -9.81, 0.0);
        let theta = 35f64.to_radians();
        let tol = 1e-6;
        let p = crate::base::params::Params::default();
        let rate = p.flow_rate(1.0 / 120.0);
        let mut scratch = FlowScratch::default();
        let s = flow(
            Rice::bare(&l, &mut h, &mut Fields::default()),
            Slope {
                force: down,
                repose_angle_rad: theta,
                tolerance_m: tol,
            },
            rate,
            Bounds::default(),
            &mut scratch,
        );
        assert_eq!(s.sweeps, 4, "ceil(dt · 480 Hz) passes");
        let d_min = l
            .pair_offset
            .iter()
            .map(|o| libm::hypot(o[0], o[1]))
            .fold(f64::MAX, f64::min);
        let most = 6.0 * rate.speed_m_s * rate.dt_s / d_min * rate.depth_m;
        assert!(
            0.5 - h[0] > 0.0 && 0.5 - h[0] <= most * (1.0 + 1e-9),
            "lost {}",
            0.5 - h[0]
        );
        for _ in 0..360 {
            flow(
                Rice::bare(&l, &mut h, &mut Fields::default()),
                Slope {
                    force: down,
                    repose_angle_rad: theta,
                    tolerance_m: tol,
                },
                rate,
                Bounds::default(),
                &mut scratch,
            );
        }
        let v1: f64 = h.iter().sum();
        // 1444 passes of ≈ 1000 pair moves each: rounding alone, ≈ 1e-13 measured.
        assert!((v1 / v0 - 1.0).abs() < 1e-12, "volume {}", v1 / v0 - 1.0);
        assert!(h.iter().all(|&f| f >= 0.0));
        for (k, &[i, j]) in l.pairs.iter().enumerate() {
            let d = libm::hypot(l.pair_offset[k][0], l.pair_offset[k][1]);
            let slope = (h[i as usize] - h[j as usize]).abs() / d;
            assert!(slope <= theta.tan() + 2.0 * tol / d + 1e-9, "slope {slope}");
        }
    }

    /// A wall of ceiling points (a blade at `x ≈ 0` over the whole pan, 2 mm above the floor)
    /// beside a tall column: the avalanche fills the wall's points to 2 mm at most and puts
    /// nothing beyond them higher than that either; volume to rounding.
    #[test]
    fn flow_stops_at_a_ceiling_and_nothing_crosses_it() {
        let l = Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap();
        let wall: Vec<f64> = (0..l.len())
            .map(|i| {
                if (l.x[i] + 0.5 * l.spacing_m).abs() < 0.75 * l.spacing_m {
                    0.002
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        let mut h = vec![0.0; l.len()];
        let start = (0..l.len())
            .filter(|&i| l.x[i] > 0.5 * l.spacing_m && l.z[i].abs() < 1e-9)
            .min_by(|&a, &b| l.x[a].total_cmp(&l.x[b]))
            .unwrap();
        h[start] = 0.3;
        let v0: f64 = h.iter().sum();
        let p = crate::base::params::Params::default();
        let mut scratch = FlowScratch::default();
        for _ in 0..360 {
            flow(
                Rice::bare(&l, &mut h, &mut Fields::default()),
                Slope {
                    force: Vec3::new(0.0, -9.81, 0.0),
                    repose_angle_rad: 35f64.to_radians(),
                    tolerance_m: 1e-6,
                },
                p.flow_rate(1.0 / 120.0),
                Bounds {
                    ceiling: Some(Ceiling { height_m: &wall }),
                    ..Default::default()
                },
                &mut scratch,
            );
        }
        let v1: f64 = h.iter().sum();
        assert!((v1 / v0 - 1.0).abs() < 1e-12, "volume {}", v1 / v0 - 1.0);
        assert!(h[start] < 0.1, "the column fell");
        for i in 0..l.len() {
            if wall[i].is_finite() {
                assert!(h[i] <= 0.002 + 1e-15, "{} m under the wall", h[i]);
            } else if l.x[i] < 0.0 {
                assert!(h[i] <= 0.002 + 1e-15, "{} m behind the wall", h[i]);
            }
        }
    }

    #[test]
    fn a_flat_layer_in_a_tilted_pan_flows_downhill_only_past_the_angle_of_repose() {
        let l = Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap();
        let theta = 35f64.to_radians();
        for (tilt_deg, moves) in [(30.0, false), (40.0, true)] {
            let t: f64 = f64::to_radians(tilt_deg);
            let force = Vec3::new(9.81 * t.sin(), -9.81 * t.cos(), 0.0);
            let mut h = vec![0.02; l.len()];
            let s = collapse(
                Rice::bare(&l, &mut h, &mut Fields::default()),
                Slope {
                    force,
                    repose_angle_rad: theta,
                    tolerance_m: 1e-7,
                },
                200,
                None,
                None,
            );
            assert_eq!(s.moved_m3 > 0.0, moves, "tilt {tilt_deg}°");
            if moves {
                let xs: f64 = (0..l.len()).map(|i| h[i] * l.x[i]).sum();
                assert!(xs > 0.0, "rice moves towards +x, the low side");
                // Along the tilt, the surface now stands at θ to the horizontal: in the pan
                // frame it rises towards the low wall at tan(β − θ) (boundary A's slope).
                let row: Vec<usize> = (0..l.len())
                    .filter(|&i| l.z[i].abs() < 1e-9 && l.x[i].abs() < 0.09 && h[i] > 0.0)
                    .collect();
                let (lo, hi) = (
                    row.iter()
                        .min_by(|&&p, &&q| l.x[p].total_cmp(&l.x[q]))
                        .unwrap(),
                    row.iter()
                        .max_by(|&&p, &&q| l.x[p].total_cmp(&l.x[q]))
                        .unwrap(),
                );
                let slope = (h[*hi] - h[*lo]) / (l.x[*hi] - l.x[*lo]);
                assert!(
                    (slope - (t - theta).tan()).abs() < 0.02,
                    "pan-frame slope {slope}"
                );
            }
        }
    }
}

#[cfg(test)]
#[path = "repose_collapse_tests.rs"]
mod repose_collapse_tests;
