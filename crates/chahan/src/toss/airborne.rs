//! Airborne rice (issue 9, thesis ch. 5 "舞い上がり"): the columns of the heightfield that took off
//! ([`crate::toss::takeoff`]) fly as a sheet and land back.
//!
//! Representation. Each lattice column that leaves the floor keeps its identity: its volume
//! `A_cell f`, its height `f`, and its launch state (world position of its base, world velocity,
//! time). Between take-off and landing the grains do not interact (Ko & Hu 2020 treat tossed
//! rice the same way), so each column's base follows the exact ballistic solution
//! `x(t) = x₀ + v₀ (t − t₀) + ½ g (t − t₀)²` from its launch — no integration error, no
//! dependence on the step rate. A heap that left together moves together: the columns' launch
//! velocities are the floor's rigid velocity field, so the sheet stays a coherent mass that
//! spreads only as fast as the pan's rotation made it. It is drawn as grains stacked in each
//! column (the same instancing as the existence-probability particles), not as one ball per
//! column.
//!
//! Landing. A column lands where its base meets the pan's rice (or floor) below it, found by
//! bisection in time within the step on the pan's interpolated pose; its volume is deposited
//! at the lattice point under it, exactly (`Heap::deposit`). A column that leaves the floor's
//! footprint is handed to the free-fall particles ([`crate::spill::free_fall`]) with its exact state:
//! over the rim it is outside the pan and lands on the plate or the counter (or back in the
//! pan over the rim); below the rim it met the wall from inside and stays in the pan. So rice
//! leaves the pan only by crossing the rim with a velocity.

use crate::base::math::{Quat, Vec3};
use crate::base::rng;
use crate::heightfield::heap::{floor_depth_m, pick_kind, Content, Heap, LayeredContent};
use crate::motion::pose::PanPose;
use crate::spill::free_fall::{FreeFall, Particle, Phase};

/// A column flying this far above the floor (pan frame) can no longer be caught: it becomes a
/// free-fall particle, m.
pub const MAX_CATCH_HEIGHT_M: f64 = 3.0;
/// Hysteresis of a landing, m: a column lands only once it is this far below the rice under
/// it, until it has been seen this far above it (from then on any touch is a landing). The
/// rice leaves the floor tangentially (the gap opens as jerk·t³/6), so rounding in the first
/// steps must not count as a landing; and a caller's motion is often piecewise linear between
/// its samples (a 120 Hz recording replayed at 240 Hz, the app's tracked hand over a frame's
/// steps), whose chord runs above the smooth motion by up to `a τ²/8` — 1 mm at 3 g and
/// τ = 1/60 s ([`crate::motion::kinematics::FLOOR_DIFFERENCE_SPAN_S`]) — and would catch the rice
/// between samples just after it left. A landing is still timed where the base meets the rice.
pub const LANDING_SLOP_M: f64 = 1e-3;
/// Bisection steps for the landing time within a step: 2⁻⁴⁰ of a step.
const LANDING_BISECTIONS: u32 = 40;
/// Drawn grain diameter as a fraction of the lattice spacing `H_m` (the existence-probability
/// particles are drawn at `H_m`; the airborne sheet the same, so a landing heap looks the same
/// before and after).
pub const GRAIN_DIAMETER_FRACTION: f64 = 1.0;
/// Most grains drawn per column.
pub const MAX_GRAINS_PER_COLUMN: usize = 12;

/// One airborne column of rice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Column {
    /// World position of the column's base at the end of the last step, m.
    pub base_m: Vec3,
    /// World velocity at launch, m/s.
    pub velocity_m_s: Vec3,
    /// Simulation time of the take-off, s.
    pub launch_time_s: f64,
    /// Time up to which landing has been checked, s.
    pub checked_time_s: f64,
    /// World position of the base at launch, m.
    pub launch_m: Vec3,
    /// Pan-local floor point it left, (x, z) m.
    pub launch_local_m: [f64; 2],
    /// Floor normal at launch, world (unit): the column's axis as drawn.
    pub normal: Vec3,
    /// Height of the column, m.
    pub height_m: f64,
    /// Rice it carries, m³.
    pub volume_m3: f64,
    /// What it carries of each field riding on the rice (`Fields`), unit × m³.
    pub content: Content,
    /// The part of `content` that was the floor layer (`heightfield::heap::FLOOR_LAYER_M`) of
    /// the column, unit × m³: it lands under the rest, or over it if the flight turned the
    /// column over.
    pub floor_content: Content,
    /// World angular velocity of the floor the column left, rad/s: a column that leaves whole
    /// keeps the rotation it had on the floor, and turns by it through its flight.
    pub spin_rad_s: Vec3,
    /// Base in the pan frame at the last check, m.
    pub previous_local_m: Vec3,
    /// How far inside the floor's outline its base was at the last check (pan frame, m).
    pub inside_m: f64,
    /// Lattice point it left (seeds the drawn grains' jitter).
    pub point: u32,
    /// Seen [`LANDING_SLOP_M`] above the rice under it at a check: from then on any touch is
    /// a landing.
    pub armed: bool,
}

impl Column {
    /// Exact ballistic position of the base at time `t_s`, world m.
    #[inline]
    pub fn position_at(&self, t_s: f64, gravity_m_s2: f64) -> Vec3 {
        let s = t_s - self.launch_time_s;
        self.launch_m + self.velocity_m_s * s + Vec3::new(0.0, -0.5 * gravity_m_s2 * s * s, 0.0)
    }
    /// Exact ballistic velocity at time `t_s`, world m/s.
    #[inline]
    pub fn velocity_at(&self, t_s: f64, gravity_m_s2: f64) -> Vec3 {
        let s = t_s - self.launch_time_s;
        self.velocity_m_s + Vec3::new(0.0, -gravity_m_s2 * s, 0.0)
    }
    /// Whether the column lands upside down at time `t_s` on a floor of world normal
    /// `floor_normal`: its axis, turned by its spin since launch, points into the floor.
    pub fn lands_turned_over(&self, t_s: f64, floor_normal: Vec3) -> bool {
        let w = self.spin_rad_s.length();
        let axis = if w > 0.0 {
            let turn =
                Quat::from_axis_angle(self.spin_rad_s * (1.0 / w), w * (t_s - self.launch_time_s));
            turn.rotate(self.normal)
        } else {
            self.normal
        };
        axis.dot(floor_normal) < 0.0
    }
    /// Highest point the base reached above its launch (world y, m) in a flight of
    /// `flight_s`: the ballistic apex `v²/2g`, or where it was caught if that came first.
    pub fn apex_height_m(&self, gravity_m_s2: f64, flight_s: f64) -> f64 {
        let vy = self.velocity_m_s.y;
        if vy <= 0.0 {
            return 0.0;
        }
        let t = if gravity_m_s2 > 0.0 {
            (vy / gravity_m_s2).min(flight_s)
        } else {
            flight_s
        };
        vy * t - 0.5 * gravity_m_s2 * t * t
    }
}

/// One column's landing back in the pan.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Landing {
    pub volume_m3: f64,
    /// Landing time − take-off time, s.
    pub flight_time_s: f64,
    /// Pan-local floor point it left and where it landed, (x, z) m.
    pub launch_local_m: [f64; 2],
    pub landing_local_m: [f64; 2],
    /// Highest point it reached above its launch, world y, m.
    pub apex_m: f64,
}

/// What the flight did this step, m³.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Flight {
    /// Landed back on the pan's rice or floor.
    pub landed_pan_m3: f64,
    /// Handed over to free-fall particles (left the floor's footprint or cannot be caught).
    pub handed_over_m3: f64,
}

/// The airborne sheet.
#[derive(Clone, Debug, Default)]
pub struct Airborne {
    pub columns: Vec<Column>,
    /// Columns that landed in the pan during the last step.
    pub landings: Vec<Landing>,
    /// Drawn grains: x, y, z (world, m) and diameter (m) each.
    pub render: Vec<f32>,
    /// The kind each grain of `render` is drawn as (0 rice, else an ingredient preset's
    /// index), by chance in proportion to its column's shares.
    pub render_kind: Vec<u8>,
    /// Latest landing time at each pan lattice point, s (−∞ where none; empty until the first
    /// landing): the take-off stage judges a point's rice only from the samples after it.
    pub arrived_s: Vec<f64>,
}

impl Airborne {
    /// Rice in the air, m³.
    pub fn volume_m3(&self) -> f64 {
        self.columns.iter().map(|c| c.volume_m3).sum()
    }

    /// Latest landing time at pan lattice point `i`, s (−∞ if none).
    pub fn arrival_s(&self, i: usize) -> f64 {
        self.arrived_s.get(i).copied().unwrap_or(f64::NEG_INFINITY)
    }

    /// Flies every column through `step`, landing those that meet the pan's rice and handing
    /// those that leave its footprint to `free_fall`.
    pub fn advance(
        &mut self,
        step: &FlightStep<'_>,
        pan: &mut Heap,
        free_fall: &mut FreeFall,
        seed: u64,
    ) -> Flight {
        let mut out = Flight::default();
        self.landings.clear();
        let upside_down = step.pose1.orientation.rotate(Vec3::Y).y <= 0.0;
        let unit = pan.lattice.cell_area_m2 * pan.lattice.spacing_m;
        // A column above the highest rice cannot land this step: no lattice look-up for it.
        // (With nothing in the air, not even the scan for the highest: a still pan's step is
        // O(1).)
        let mut top = if self.columns.is_empty() {
            0.0
        } else {
            pan.height_m.iter().copied().fold(0.0, f64::max)
        };
        let mut i = 0;
        while i < self.columns.len() {
            let c = self.columns[i];
            match fate(&c, step, pan, top, upside_down) {
                Fate::Lands { surface_m } => {
                    let landed_on_m = self.land(&c, surface_m, step, pan);
                    top = top.max(landed_on_m);
                    out.landed_pan_m3 += c.volume_m3;
                    self.columns.swap_remove(i);
                }
                Fate::HandedOver { inside_pan } => {
                    out.handed_over_m3 += c.volume_m3;
                    let (t0, g, spacing_m) = (step.t0_s, step.gravity_m_s2, pan.lattice.spacing_m);
                    hand_over(&c, t0, g, inside_pan, unit, spacing_m, free_fall);
                    self.columns.swap_remove(i);
                }
                Fate::Flies {
                    base_m,
                    local_m,
                    inside_m,
                    surface_m,
                } => {
                    let col = &mut self.columns[i];
                    col.base_m = base_m;
                    col.previous_local_m = local_m;
                    col.inside_m = inside_m;
                    col.checked_time_s = step.t1_s;
                    col.armed |= local_m.y > surface_m + LANDING_SLOP_M;
                    i += 1;
                }
            }
        }
        self.draw(pan, step.pose1, seed);
        out
    }

    /// Lands column `c` on the pan's rice, `surface_m` over the floor under it, at the moment
    /// its base meets it: deposits its volume and what it carries there, records the arrival
    /// and the landing. Returns the rice's height where it landed, m.
    fn land(&mut self, c: &Column, surface_m: f64, step: &FlightStep<'_>, pan: &mut Heap) -> f64 {
        let g = step.gravity_m_s2;
        let from = c.checked_time_s.max(step.t0_s).min(step.t1_s);
        let t = landing_time(c, from, step, surface_m);
        let pose = step.pose_at(t);
        let at = pose.to_local(c.position_at(t, g));
        let xz = pan.container.clamp_inside(at.x, at.z, 0.0);
        let layers = LayeredContent {
            total: c.content,
            floor: c.floor_content,
        };
        let floor_m3 = floor_depth_m(c.height_m) * pan.lattice.cell_area_m2;
        let turned = c.lands_turned_over(t, pose.orientation.rotate(Vec3::Y));
        pan.deposit_column(xz[0], xz[1], c.volume_m3, floor_m3, &layers, turned);
        if self.arrived_s.len() != pan.lattice.len() {
            self.arrived_s = vec![f64::NEG_INFINITY; pan.lattice.len()];
        }
        let k = pan.lattice.nearest(xz[0], xz[1]);
        self.arrived_s[k] = self.arrived_s[k].max(t);
        self.landings.push(Landing {
            volume_m3: c.volume_m3,
            flight_time_s: t - c.launch_time_s,
            launch_local_m: c.launch_local_m,
            landing_local_m: xz,
            apex_m: c.apex_height_m(g, t - c.launch_time_s),
        });
        pan.height_m[k]
    }

    /// Grains stacked along each column's axis with a little jitter; below the rim they are
    /// kept half a grain inside the walls, so an edge column's grains do not poke through them.
    fn draw(&mut self, pan: &Heap, pose: &PanPose, seed: u64) {
        let spacing_m = pan.lattice.spacing_m;
        let k_s = pan.container.wall_height_m();
        self.render.clear();
        self.render_kind.clear();
        let d = spacing_m * GRAIN_DIAMETER_FRACTION;
        for c in &self.columns {
            let n = ((c.height_m / d).ceil() as usize).clamp(1, MAX_GRAINS_PER_COLUMN);
            // Two directions across the column's axis for the jitter.
            let a = if c.normal.x.abs() < 0.9 {
                Vec3::new(1.0, 0.0, 0.0)
            } else {
                Vec3::new(0.0, 0.0, 1.0)
            };
            let u = c.normal.cross(a);
            let u = u * (1.0 / u.length());
            let w = c.normal.cross(u);
            // The floor polygon's inside distance changes at most as fast as the point moves:
            // a column whose base is farther inside than its axis leans plus the jitter's reach
            // and half a grain needs no grain kept off the walls.
            let axis = pose.orientation.inverse_rotate(c.normal);
            let lean = c.height_m * libm::hypot(axis.x, axis.z);
            let clear = c.inside_m > lean + 0.5 * spacing_m * std::f64::consts::SQRT_2 + 0.5 * d;
            for g in 0..n {
                let key = (c.point as u64) << 8 | g as u64;
                let ju = rng::uniform(seed, 0x41_49_52, key) - 0.5;
                let jw = rng::uniform(seed, 0x41_49_53, key) - 0.5;
                // No grain's centre below half a grain above the base: a thin column (less rice
                // than a grain) drawn at half its height would stick through the pan's floor.
                let up = (c.height_m * (g as f64 + 0.5) / n as f64).max(0.5 * d);
                let mut p = c.base_m
                    + c.normal * up
                    + u * (0.5 * spacing_m * ju)
                    + w * (0.5 * spacing_m * jw);
                if !clear {
                    let local = pose.to_local(p);
                    if local.y < k_s {
                        let xz = pan.container.clamp_inside(local.x, local.z, 0.5 * d);
                        if xz[0] != local.x || xz[1] != local.z {
                            p = pose.to_world(Vec3::new(xz[0], local.y, xz[1]));
                        }
                    }
                }
                self.render
                    .extend_from_slice(&[p.x as f32, p.y as f32, p.z as f32, d as f32]);
                let kinds = &pan.fields.kinds;
                self.render_kind.push(if kinds.is_empty() {
                    0
                } else {
                    let u = rng::uniform(seed, 0x41_49_54, key);
                    pick_kind(kinds, |f| c.content[f] / c.volume_m3, u)
                });
            }
        }
    }
}

/// The step an airborne sheet flies through: the pan's pose at its start and end (in between
/// the poses are interpolated) and gravity.
#[derive(Clone, Copy, Debug)]
pub struct FlightStep<'a> {
    /// Start of the step, s.
    pub t0_s: f64,
    /// The pan at `t0_s`.
    pub pose0: &'a PanPose,
    /// End of the step, s.
    pub t1_s: f64,
    /// The pan at `t1_s`.
    pub pose1: &'a PanPose,
    /// Gravity, m/s² (along −y, world).
    pub gravity_m_s2: f64,
}

impl FlightStep<'_> {
    /// The pan's pose at time `t` within the step.
    fn pose_at(&self, t: f64) -> PanPose {
        interpolate(self.pose0, self.pose1, self.t0_s, self.t1_s, t)
    }
}

/// What becomes of a flying column at the end of a step.
enum Fate {
    /// It meets the rice under it, `surface_m` over the floor (pan frame, m).
    Lands { surface_m: f64 },
    /// It leaves the floor's footprint (below the rim: `inside_pan`, it met the wall from
    /// inside) or flies out of reach: a free-fall particle.
    HandedOver { inside_pan: bool },
    /// It flies on: its base at the step's end, world and pan frame (m), how far inside the
    /// floor's outline it is (m), and the rice's height under it (or the highest rice's, m).
    Flies {
        base_m: Vec3,
        local_m: Vec3,
        inside_m: f64,
        surface_m: f64,
    },
}

/// Where column `c` is at the end of `step` and what that makes of it. `top_m` is the highest
/// rice in the pan (a column above it cannot land: no lattice look-up).
fn fate(c: &Column, step: &FlightStep<'_>, pan: &Heap, top_m: f64, upside_down: bool) -> Fate {
    let k_s = pan.container.wall_height_m();
    let p1 = c.position_at(step.t1_s, step.gravity_m_s2);
    let local = step.pose1.to_local(p1);
    let inside = pan.container.inside_distance(local.x, local.z);
    if inside >= 0.0 {
        let surface = if local.y > top_m + LANDING_SLOP_M {
            top_m
        } else {
            pan.height_m[pan.lattice.nearest(local.x, local.z)]
        };
        if local.y <= surface && (c.armed || local.y < surface - LANDING_SLOP_M) {
            return Fate::Lands { surface_m: surface };
        }
        if local.y > k_s && (upside_down || local.y > MAX_CATCH_HEIGHT_M) {
            return Fate::HandedOver { inside_pan: false };
        }
        Fate::Flies {
            base_m: p1,
            local_m: local,
            inside_m: inside,
            surface_m: surface,
        }
    } else {
        // Left the footprint: over the rim if it was above the rim on either side of the
        // step, else it met the wall from inside.
        let over_rim = c.previous_local_m.y >= k_s || local.y >= k_s;
        Fate::HandedOver {
            inside_pan: !over_rim,
        }
    }
}

/// The pan's pose at time `t` within the step (positions and orientations interpolated).
fn interpolate(pose0: &PanPose, pose1: &PanPose, t0: f64, t1: f64, t: f64) -> PanPose {
    let s = if t1 > t0 {
        ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
    } else {
        1.0
    };
    pose0.interpolate(pose1, s)
}

/// The moment in [from, t1] the column's base meets height `surface_m` over the floor.
fn landing_time(c: &Column, from: f64, step: &FlightStep<'_>, surface_m: f64) -> f64 {
    let above = |t: f64| {
        step.pose_at(t)
            .to_local(c.position_at(t, step.gravity_m_s2))
            .y
            - surface_m
    };
    if above(from) <= 0.0 {
        return from;
    }
    let (mut lo, mut hi) = (from, step.t1_s);
    for _ in 0..LANDING_BISECTIONS {
        let mid = 0.5 * (lo + hi);
        if above(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// Turns a column into one free-fall particle with its exact state at `t0` (the free-fall
/// stage then moves it through the step).
fn hand_over(
    c: &Column,
    t0: f64,
    g: f64,
    inside_pan: bool,
    unit_m3: f64,
    spacing_m: f64,
    free_fall: &mut FreeFall,
) {
    let t = t0.max(c.launch_time_s);
    free_fall.particles.push(Particle {
        position_m: c.position_at(t, g),
        velocity_m_s: c.velocity_at(t, g),
        volume_m3: c.volume_m3,
        content: c.content,
        diameter_m: spacing_m * libm::cbrt(c.volume_m3 / unit_m3),
        phase: Phase::Flight,
        previous_local_m: c.previous_local_m,
        inside_pan,
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::base::math::Quat;
    use crate::heightfield::container::Container;
    use crate::heightfield::heap::MAX_FIELDS;
    use crate::heightfield::lattice::{Lattice, LatticeSpec};

    const G: f64 = 9.81;
    const DT: f64 = 1.0 / 120.0;

    /// The round pan with a layer `depth_m` deep all over its floor.
    fn pan(depth_m: f64) -> Heap {
        let c = Container::round_pan();
        let l = Lattice::new(&c, LatticeSpec::Ring { rings: 10 }).unwrap();
        let mut h = Heap::new(c, l);
        h.height_m.iter_mut().for_each(|f| *f = depth_m);
        h
    }

    /// A column of `height_m` launched at `t_s` from pan-local (x, y, z) of a level pan at
    /// `pose`, with world velocity `v`.
    fn column(pose: &PanPose, at: Vec3, v: Vec3, t_s: f64, height_m: f64, pan: &Heap) -> Column {
        let base = pose.to_world(at);
        let volume = height_m * pan.lattice.cell_area_m2;
        Column {
            base_m: base,
            velocity_m_s: v,
            launch_time_s: t_s,
            checked_time_s: t_s,
            launch_m: base,
            launch_local_m: [at.x, at.z],
            normal: pose.orientation.rotate(Vec3::Y),
            height_m,
            volume_m3: volume,
            content: [0.0; MAX_FIELDS],
            floor_content: [0.0; MAX_FIELDS],
            spin_rad_s: Vec3::ZERO,
            previous_local_m: at,
            inside_m: pan.container.inside_distance(at.x, at.z),
            point: pan.lattice.nearest(at.x, at.z) as u32,
            armed: false,
        }
    }

    /// A column lands turned over when its spin has turned its axis past the floor's plane:
    /// unspun, or spun a little short of a quarter turn, it lands the right way up; spun by half a turn
    /// (about a horizontal axis, π rad over a 0.25 s flight), or by three eighths, upside down.
    #[test]
    fn a_column_lands_turned_over_once_its_spin_has_turned_it_past_the_floor_plane() {
        let p = pan(0.01);
        let level = PanPose::new(Vec3::new(0.0, 0.15, 0.0), Quat::IDENTITY);
        let mut c = column(&level, Vec3::new(0.0, 0.01, 0.0), Vec3::ZERO, 1.0, 0.01, &p);
        let up = Vec3::Y;
        let flight = 0.25;
        assert!(!c.lands_turned_over(1.0 + flight, up), "unspun");
        for (turns, over) in [(0.24, false), (0.375, true), (0.5, true), (0.2, false)] {
            let rate = 2.0 * core::f64::consts::PI * turns / flight;
            c.spin_rad_s = Vec3::new(rate, 0.0, 0.0);
            assert_eq!(
                c.lands_turned_over(1.0 + flight, up),
                over,
                "spun {turns} of a turn about x"
            );
        }
    }

    /// The step from `t0` (pan at `pose0`) to `t1` (pan at `pose1`) under gravity `g`.
    fn step<'a>(
        t0: f64,
        pose0: &'a PanPose,
        t1: f64,
        pose1: &'a PanPose,
        g: f64,
    ) -> FlightStep<'a> {
        FlightStep {
            t0_s: t0,
            pose0,
            t1_s: t1,
            pose1,
            gravity_m_s2: g,
        }
    }

    /// A level pan rising at `w` m/s: its pose at `t`.
    fn rising(w: f64, t: f64) -> PanPose {
        PanPose::new(Vec3::new(0.0, w * t, 0.0), Quat::IDENTITY)
    }

    /// Flies `air` from `t` step by step until `until` (no column left or the time is up).
    fn fly(air: &mut Airborne, pan: &mut Heap, ff: &mut FreeFall, w: f64, t: &mut f64) -> Flight {
        let mut total = Flight::default();
        while !air.columns.is_empty() && *t < 2.0 {
            let (pose0, pose1) = (rising(w, *t), rising(w, *t + DT));
            let f = air.advance(&step(*t, &pose0, *t + DT, &pose1, G), pan, ff, 7);
            total.landed_pan_m3 += f.landed_pan_m3;
            total.handed_over_m3 += f.handed_over_m3;
            *t += DT;
            // In flight, each base is exactly on its ballistic arc.
            for c in &air.columns {
                assert_eq!(c.base_m, c.position_at(*t, G));
                assert_eq!(c.checked_time_s, *t);
            }
        }
        total
    }

    /// A projectile thrown up at `v_y` relative to a floor rising at a steady `w` comes back
    /// to the floor's rice after `2 (v_y − w) / g`, `v_x` that time further along: the column
    /// lands there, at that time (bisection within the step), having risen `v_y² / 2g` above
    /// its launch, and its whole volume joins the pan's rice at the landing point, which
    /// records when it arrived.
    #[test]
    fn column_flies_the_ballistic_arc_and_lands_back_on_the_rice_at_the_range() {
        let (depth, w) = (0.01, 0.3);
        let mut pan = pan(depth);
        let before = pan.volume_m3();
        let (t0, v) = (0.05, Vec3::new(0.5, 1.0, -0.2));
        let start = Vec3::new(-0.05, depth, 0.02);
        let mut air = Airborne::default();
        air.columns
            .push(column(&rising(w, t0), start, v, t0, 0.02, &pan));
        let volume = air.volume_m3();
        let mut ff = FreeFall::default();
        let mut t = t0;
        let flight = fly(&mut air, &mut pan, &mut ff, w, &mut t);
        let time = 2.0 * (v.y - w) / G;
        assert_eq!(flight.landed_pan_m3, volume);
        assert_eq!(flight.handed_over_m3, 0.0);
        assert!(ff.particles.is_empty() && air.columns.is_empty());
        assert_eq!(air.landings.len(), 1);
        let landing = air.landings[0];
        assert!(
            (landing.flight_time_s - time).abs() < 1e-9,
            "{landing:?} vs {time}"
        );
        let (x, z) = (start.x + v.x * time, start.z + v.z * time);
        assert!((landing.landing_local_m[0] - x).abs() < 1e-9, "{landing:?}");
        assert!((landing.landing_local_m[1] - z).abs() < 1e-9, "{landing:?}");
        assert_eq!(landing.launch_local_m, [start.x, start.z]);
        assert!(
            (landing.apex_m - v.y * v.y / (2.0 * G)).abs() < 1e-12,
            "{landing:?}"
        );
        assert_eq!(landing.volume_m3, volume);
        assert!((pan.volume_m3() - before - volume).abs() < 1e-15);
        let k = pan.lattice.nearest(x, z);
        assert!(pan.height_m[k] > depth);
        assert!((air.arrival_s(k) - (t0 + time)).abs() < 1e-9);
        assert_eq!(air.arrival_s(k + 1), f64::NEG_INFINITY);
    }

    /// A column that leaves the floor's footprint becomes one free-fall particle with its
    /// exact ballistic state at the start of that step and all its volume (drawn as one clump
    /// of its volume, `H_m ∛(V / (A H_m))`): over the rim (above it at either end of the
    /// step) it is outside the pan, below the rim it met the wall from inside and stays in
    /// the pan; one flown higher than
    /// [`MAX_CATCH_HEIGHT_M`], and one over the rim of a pan turned upside down, are handed
    /// over above the floor too.
    #[test]
    fn column_leaving_the_footprint_or_out_of_reach_becomes_a_particle_with_its_state() {
        let cases = [
            // (launch local, velocity, upside down, inside the pan after)
            (
                Vec3::new(0.10, 0.0, 0.0),
                Vec3::new(1.5, 2.0, 0.0),
                false,
                false,
            ),
            (
                Vec3::new(0.15, 0.0, 0.0),
                Vec3::new(1.0, 0.3, 0.0),
                false,
                true,
            ),
            // Above the rim at the last check, below it once past the wall: over the rim.
            (
                Vec3::new(0.155, 0.07, 0.0),
                Vec3::new(1.0, -1.2, 0.0),
                false,
                false,
            ),
            (
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(0.0, 9.0, 0.0),
                false,
                false,
            ),
            (
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(0.0, 0.0, 0.0),
                true,
                false,
            ),
        ];
        for (at, v, upside_down, inside) in cases {
            check_hand_over(at, v, upside_down, inside);
        }
    }

    /// A column launched from `at` (pan-local, m) at `v` (world, m/s) in the round pan, level
    /// or `upside_down`, is handed over as one particle with its exact state at the start of
    /// the step it left in, inside the pan or not as `inside` says.
    fn check_hand_over(at: Vec3, v: Vec3, upside_down: bool, inside: bool) {
        let k_s = Container::round_pan().wall_height_m();
        let r = 0.1625;
        let mut pan = pan(0.0);
        let turn = if upside_down {
            core::f64::consts::PI
        } else {
            0.0
        };
        let pose = PanPose::new(
            Vec3::ZERO,
            Quat::from_axis_angle(Vec3::new(1.0, 0.0, 0.0), turn),
        );
        // Upside down, the column starts above the (turned) rim, falling away from it.
        let at = if upside_down {
            Vec3::new(0.0, 0.1, 0.0)
        } else {
            at
        };
        let mut air = Airborne::default();
        air.columns.push(column(&pose, at, v, 0.0, 0.01, &pan));
        let volume = air.volume_m3();
        let mut ff = FreeFall::default();
        let mut t = 0.0;
        let mut handed = 0.0;
        while !air.columns.is_empty() && t < 3.0 {
            handed += air
                .advance(&step(t, &pose, t + DT, &pose, G), &mut pan, &mut ff, 7)
                .handed_over_m3;
            t += DT;
        }
        let case = format!("{at:?} {v:?} upside down {upside_down}");
        assert_eq!(handed, volume, "{case}");
        assert_eq!(ff.particles.len(), 1, "{case}");
        let p = &ff.particles[0];
        let c = column(&pose, at, v, 0.0, 0.01, &pan);
        let from = t - DT;
        assert!(
            (p.position_m - c.position_at(from, G)).length() < 1e-12,
            "{case}"
        );
        assert!(
            (p.velocity_m_s - c.velocity_at(from, G)).length() < 1e-12,
            "{case}"
        );
        assert_eq!((p.volume_m3, p.phase), (volume, Phase::Flight), "{case}");
        let unit = pan.lattice.cell_area_m2 * pan.lattice.spacing_m;
        let d = pan.lattice.spacing_m * libm::cbrt(volume / unit);
        assert!((p.diameter_m - d).abs() < 1e-15, "{case}");
        assert_eq!(p.inside_pan, inside, "{case}");
        // Where it went: out of the footprint (over or under the rim), or out of reach.
        let local = pose.to_local(c.position_at(t, G));
        let out = pan.container.inside_distance(local.x, local.z) < 0.0;
        match (at.x, v.y) {
            (x, _) if x > 0.0 => {
                assert!(out, "{case}");
                let over = local.y >= k_s || pose.to_local(c.position_at(from, G)).y >= k_s;
                assert_eq!(over, !inside, "{case}");
                assert!(libm::hypot(local.x, local.z) > 0.9 * r);
            }
            (_, vy) if vy > 0.0 => assert!(local.y > MAX_CATCH_HEIGHT_M && !out, "{case}"),
            _ => assert!(local.y > k_s && !out, "{case}: {local:?}"),
        }
    }

    /// The apex of a flight: `v_y² / 2g` once the base has passed it, the height reached at
    /// the catch `v_y t − ½ g t²` if it is caught on the way up, none for a column launched
    /// downwards or level, and `v_y t` without gravity.
    #[test]
    fn apex_is_v_squared_over_2g_or_the_height_reached_when_caught_first() {
        let pan = pan(0.0);
        let pose = rising(0.0, 0.0);
        let c = column(&pose, Vec3::ZERO, Vec3::new(0.3, 2.0, 0.0), 0.0, 0.01, &pan);
        assert!((c.apex_height_m(G, 1.0) - 4.0 / (2.0 * G)).abs() < 1e-15);
        assert!((c.apex_height_m(G, 0.1) - (0.2 - 0.5 * G * 0.01)).abs() < 1e-15);
        assert_eq!(c.apex_height_m(0.0, 0.1), 0.2);
        for vy in [0.0, -1.0] {
            let c = column(&pose, Vec3::ZERO, Vec3::new(0.3, vy, 0.0), 0.0, 0.01, &pan);
            assert_eq!(c.apex_height_m(G, 1.0), 0.0);
        }
        // The exact ballistic state, 0.37 s after a launch at 0.2 s.
        let c = column(
            &pose,
            Vec3::ZERO,
            Vec3::new(0.3, -1.0, 0.0),
            0.2,
            0.01,
            &pan,
        );
        let t = 0.37;
        let p = c.position_at(0.2 + t, G);
        assert!((p - Vec3::new(0.3 * t, -t - 0.5 * G * t * t, 0.0)).length() < 1e-15);
        let v = c.velocity_at(0.2 + t, G);
        assert!((v - Vec3::new(0.3, -1.0 - G * t, 0.0)).length() < 1e-15);
    }

    /// Columns (base x, base z, height; m) of grains `d` across in `pan`: mid-pan thin, thick
    /// and very tall; 1 mm inside the wall; and eight 4-grain columns round the pan 0.7
    /// spacings inside it (a grain jittered towards the wall may come within half a grain of
    /// it).
    fn columns_mid_pan_and_by_the_wall(pan: &Heap, d: f64) -> Vec<(f64, f64, f64)> {
        let r = pan.container.inradius_m();
        let near = r - 0.7 * pan.lattice.spacing_m;
        let mut cols = vec![
            (0.0, 0.0, 0.2 * d),
            (0.02, 0.0, 3.5 * d),
            (-0.05, 0.0, 40.0 * d),
            (r - 0.001, 0.0, 2.0 * d),
        ];
        for k in 0..8 {
            let (s, c) = libm::sincos(k as f64 * core::f64::consts::FRAC_PI_4);
            cols.push((near * c, near * s, 4.0 * d));
        }
        cols
    }

    /// Each flying column is drawn as grains of `H_m` stacked along its axis: `⌈f / H_m⌉` of
    /// them (at least one, at most [`MAX_GRAINS_PER_COLUMN`]), centred at the heights
    /// `f (g + ½) / n` over its base (none lower than half a grain), within half a spacing of
    /// the axis across it, and, below the rim, every grain's centre at least half a grain
    /// inside the pan's walls.
    #[test]
    fn flying_columns_are_drawn_as_stacked_grains_inside_the_walls() {
        let pan = pan(0.0);
        let d = pan.lattice.spacing_m * GRAIN_DIAMETER_FRACTION;
        let pose = rising(0.0, 0.0);
        let r = pan.container.inradius_m();
        let mut air = Airborne::default();
        let cols = columns_mid_pan_and_by_the_wall(&pan, d);
        for &(x, z, h) in &cols {
            let mut c = column(&pose, Vec3::new(x, 0.002, z), Vec3::ZERO, 0.0, h, &pan);
            c.base_m = pose.to_world(Vec3::new(x, 0.002, z));
            air.columns.push(c);
        }
        air.draw(&pan, &pose, 3);
        let grains: Vec<[f64; 4]> = air
            .render
            .chunks(4)
            .map(|g| [g[0] as f64, g[1] as f64, g[2] as f64, g[3] as f64])
            .collect();
        let counts: Vec<usize> = cols
            .iter()
            .map(|&(_, _, h)| ((h / d).ceil() as usize).clamp(1, MAX_GRAINS_PER_COLUMN))
            .collect();
        assert_eq!(counts[..4], [1, 4, MAX_GRAINS_PER_COLUMN, 2]);
        assert_eq!(grains.len(), counts.iter().sum::<usize>());
        let mut k = 0;
        let mut at_margin = 0;
        for (j, &(x, z, h)) in cols.iter().enumerate() {
            let n = counts[j];
            for g in 0..n {
                let [gx, gy, gz, gd] = grains[k];
                k += 1;
                let up = (h * (g as f64 + 0.5) / n as f64).max(0.5 * d);
                let at = format!("column {j} grain {g}: {:?}", grains[k - 1]);
                assert!((gd - d).abs() < 1e-6 * d, "{at}");
                assert!((gy - (0.002 + up)).abs() < 1e-6, "{at}");
                assert!(gy - 0.002 >= 0.5 * d - 1e-6, "{at}");
                let across = libm::hypot(gx - x, gz - z);
                let inside = pan.container.inside_distance(gx, gz);
                if x < 0.9 * r {
                    assert!(across <= 0.5 * pan.lattice.spacing_m * 1.5, "{at}");
                }
                if gy < pan.container.wall_height_m() {
                    assert!(inside >= 0.5 * d - 1e-6, "{at}: {inside} inside");
                    if j >= 4 && (inside - 0.5 * d).abs() < 1e-6 {
                        at_margin += 1; // kept off the wall
                    }
                }
            }
        }
        assert!(
            at_margin > 0,
            "no grain of the columns near the wall needed keeping off it"
        );
    }

    /// A column lands on the rice under it, not at the height of the tallest rice elsewhere:
    /// hovering (no gravity) 0.5 mm below the top of a 5 cm pile at the wall, over a 1 cm
    /// layer, it stays in the air; lowered to 0.5 mm under the layer's surface it lands.
    #[test]
    fn column_lands_on_the_rice_under_it_not_at_the_tallest_rice_elsewhere() {
        let mut pan = pan(0.01);
        let wall = (0..pan.lattice.len())
            .find(|&i| pan.lattice.x[i] > 0.14)
            .unwrap();
        pan.height_m[wall] = 0.05;
        let pose = rising(0.0, 0.0);
        for (y, lands) in [(0.05 - 0.0005, false), (0.01 - 0.0005, true)] {
            let mut air = Airborne::default();
            let mut c = column(&pose, Vec3::new(-0.05, y, 0.0), Vec3::ZERO, 0.0, 0.01, &pan);
            c.armed = true; // seen above the rice earlier
            air.columns.push(c);
            let mut ff = FreeFall::default();
            let mut p = pan.clone();
            let f = air.advance(&step(0.0, &pose, DT, &pose, 0.0), &mut p, &mut ff, 7);
            assert_eq!(f.landed_pan_m3 > 0.0, lands, "at {y} m");
            assert_eq!(air.columns.is_empty(), lands, "at {y} m");
        }
    }

    /// The landing's hysteresis (LANDING_SLOP_M): a column not yet seen a millimetre above
    /// the rice under it (it leaves the floor tangentially) lands only once it is a
    /// millimetre below that rice — 2 mm under it, it lands at once; 0.5 mm under it, it
    /// flies on, and is armed once it rises clear.
    #[test]
    fn column_not_yet_clear_of_the_rice_lands_only_once_a_millimetre_below_it() {
        let depth = 0.01;
        let pan0 = pan(depth);
        let pose = rising(0.0, 0.0);
        for (below, lands) in [(0.002, true), (0.0005, false)] {
            let mut pan = pan0.clone();
            let mut air = Airborne::default();
            let at = Vec3::new(0.0, depth - below, 0.0);
            air.columns
                .push(column(&pose, at, Vec3::ZERO, 0.0, 0.01, &pan));
            let mut ff = FreeFall::default();
            let f = air.advance(&step(0.0, &pose, DT, &pose, 0.0), &mut pan, &mut ff, 7);
            assert_eq!(f.landed_pan_m3 > 0.0, lands, "{below} m below");
            if !lands {
                assert!(!air.columns[0].armed);
                air.columns[0].velocity_m_s = Vec3::new(0.0, 0.3, 0.0);
                air.columns[0].launch_time_s = DT;
                air.columns[0].launch_m = pose.to_world(at);
                air.advance(&step(DT, &pose, 2.0 * DT, &pose, 0.0), &mut pan, &mut ff, 7);
                assert!(air.columns[0].armed, "rose 2.5 mm: clear of the rice");
            }
        }
    }

    /// A pan rising faster than the rice it threw catches it on the rice's way up: thrown at
    /// 1 m/s from 1 mm above a layer rising at 1.5 m/s, it meets the layer when
    /// `0.001 + (v − w) s − ½ g s² = 0`, and the landing reports the height it had reached
    /// then, `v s − ½ g s²`, not the apex `v² / 2g` it never reached.
    #[test]
    fn column_caught_on_its_way_up_reports_the_height_it_reached() {
        let (depth, w, v) = (0.01, 1.5, 1.0);
        let mut pan = pan(depth);
        let t0 = 0.05;
        let mut air = Airborne::default();
        let at = Vec3::new(0.0, depth + 0.001, 0.0);
        air.columns.push(column(
            &rising(w, t0),
            at,
            Vec3::new(0.0, v, 0.0),
            t0,
            0.01,
            &pan,
        ));
        let mut ff = FreeFall::default();
        let mut t = t0;
        fly(&mut air, &mut pan, &mut ff, w, &mut t);
        let (b, c) = (v - w, 0.001);
        let s = (b + (b * b + 2.0 * G * c).sqrt()) / G;
        let l = air.landings[0];
        assert!((l.flight_time_s - s).abs() < 1e-9, "{l:?} vs {s}");
        assert!((l.apex_m - (v * s - 0.5 * G * s * s)).abs() < 1e-9, "{l:?}");
        assert!(l.apex_m < 0.1 * v * v / (2.0 * G));
    }

    /// A column flying on its side (axis along x or z, a pan turned over its edge) is drawn
    /// as grains along that axis, jittered across it only, never a NaN.
    #[test]
    fn column_on_its_side_is_drawn_along_its_axis() {
        let pan = pan(0.0);
        let spacing = pan.lattice.spacing_m;
        let d = spacing * GRAIN_DIAMETER_FRACTION;
        let pose = rising(0.0, 0.0);
        for axis in [Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 0.0, -1.0)] {
            let mut air = Airborne::default();
            let base = Vec3::new(0.0, 0.1, 0.0);
            let mut c = column(&pose, base, Vec3::ZERO, 0.0, 3.0 * d, &pan);
            c.normal = axis;
            air.columns.push(c);
            air.draw(&pan, &pose, 3);
            assert_eq!(air.render.len(), 3 * 4);
            for (g, grain) in air.render.chunks(4).enumerate() {
                let p = Vec3::new(grain[0] as f64, grain[1] as f64, grain[2] as f64);
                let on_axis = base + axis * (d * (g as f64 + 0.5));
                let off = p - on_axis;
                assert!(off.is_finite(), "{axis:?}: {p:?}");
                assert!(
                    off.dot(axis).abs() < 1e-6,
                    "{axis:?}: {off:?} along the axis"
                );
                assert!(off.length() <= 0.25 * spacing * 1.5, "{axis:?}: {off:?}");
            }
        }
    }

    /// The jitter fills the column's cross-section, a spacing square, whatever way its axis
    /// leans: on a column leaning 40° (twelve grains, twice over) some grain lies more than
    /// 0.22 spacings off the axis (the square reaches 0.35), none further than the square's
    /// corner, and no two grains are jittered alike.
    #[test]
    fn jitter_spans_the_column_cross_section_on_a_leaning_axis() {
        let pan = pan(0.0);
        let spacing = pan.lattice.spacing_m;
        let d = spacing * GRAIN_DIAMETER_FRACTION;
        let pose = rising(0.0, 0.0);
        let (s, c) = libm::sincos(40f64.to_radians());
        let axis = Vec3::new(s, c, 0.0);
        let mut air = Airborne::default();
        let bases = [Vec3::new(-0.05, 0.1, 0.0), Vec3::new(0.0, 0.1, -0.05)];
        for base in bases {
            let mut col = column(&pose, base, Vec3::ZERO, 0.0, 12.0 * d, &pan);
            col.normal = axis;
            air.columns.push(col);
        }
        air.draw(&pan, &pose, 11);
        let mut widest = 0.0f64;
        let mut offsets: Vec<[f64; 3]> = Vec::new();
        for (k, grain) in air.render.chunks(4).enumerate() {
            let (base, g) = (bases[k / 12], k % 12);
            let p = Vec3::new(grain[0] as f64, grain[1] as f64, grain[2] as f64);
            let off = p - (base + axis * (d * (g as f64 + 0.5)));
            assert!(off.dot(axis).abs() < 1e-6, "{off:?}");
            assert!(off.length() <= 0.5 * spacing * core::f64::consts::FRAC_1_SQRT_2 + 1e-6);
            widest = widest.max(off.length());
            offsets.push(off.to_array());
        }
        // Each grain its own jitter, within a column and between the two.
        for i in 0..offsets.len() {
            for j in 0..i {
                let gap = Vec3::from_array(offsets[i]) - Vec3::from_array(offsets[j]);
                assert!(gap.length() > 1e-6, "grains {i} and {j} jittered alike");
            }
        }
        assert!(
            widest > 0.22 * spacing,
            "widest jitter {} spacings",
            widest / spacing
        );
    }

    /// The same on a rectangular tray, whose walls face exactly along ±z: grains of columns
    /// 0.7 spacings from the ±z walls are kept half a grain inside them (moved along z only).
    #[test]
    fn grains_near_a_trays_straight_walls_are_kept_inside_them() {
        let c = Container::square_tray();
        let l = Lattice::new(&c, LatticeSpec::Square { spacing_m: 0.01 }).unwrap();
        let tray = Heap::new(c, l);
        let d = tray.lattice.spacing_m * GRAIN_DIAMETER_FRACTION;
        let pose = rising(0.0, 0.0);
        let near = 0.15 - 0.7 * tray.lattice.spacing_m;
        let mut air = Airborne::default();
        for (x, z) in [(0.0, near), (0.05, near), (-0.04, -near), (0.08, -near)] {
            let mut col = column(
                &pose,
                Vec3::new(x, 0.002, z),
                Vec3::ZERO,
                0.0,
                3.0 * d,
                &tray,
            );
            col.base_m = pose.to_world(Vec3::new(x, 0.002, z));
            air.columns.push(col);
        }
        air.draw(&tray, &pose, 5);
        let mut at_margin = 0;
        for g in air.render.chunks(4) {
            let inside = tray.container.inside_distance(g[0] as f64, g[2] as f64);
            assert!(inside >= 0.5 * d - 1e-6, "{g:?}: {inside} inside");
            at_margin += usize::from((inside - 0.5 * d).abs() < 1e-6);
        }
        assert!(at_margin > 0);
    }
}
