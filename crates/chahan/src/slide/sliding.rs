//! The group's sliding (2.12, our reading, model.md §3): the default model's deformation
//! surface moves the centroid by the group's sliding distance this step, the group starting
//! to slide past static friction and braked by kinetic friction while it moves (2.12's
//! `F'_s`, `F'_k`), no further than the wall (2.6–2.11, [`wall_reaction`]) and the rice's
//! repose ([`pile_slope`]) let it pile up; and the rest against the wall
//! ([`Sliding::stop_at_wall`]), judged on the whole step after the repose collapse — the rule
//! that actually stops the rice against a wall in this model (2.11's `a` stays near `T`).

use crate::base::math::Vec3;
use crate::base::params::Params;
use crate::base::report::StepStats;
use crate::heightfield::lattice::Lattice;
use crate::slide::deformation_surface::{self, GroupMoments, Surface};
use crate::slide::wall_reaction;

/// Piling the push may cause beyond the repose slope, as a slope: absorbs the second-order
/// hump the half-ellipse itself makes on an open floor.
pub const PILE_SLACK: f64 = 0.005;

/// How far the force must turn from the one the group came to rest under before it slides
/// again, rad.
pub const REST_TOLERANCE_RAD: f64 = 0.5 * core::f64::consts::PI / 180.0;

/// The rice rests against the wall once the push and the collapse together move the centroid
/// by no more than this fraction of what the surface alone would have moved: a step that
/// slides keeps ~all of it (λ ≈ 1 on an open floor), one into a wall the pile limit undoes
/// keeps ~none; a tenth lies well between the two and far above rounding.
pub const REST_SHIFT_FRACTION: f64 = 0.1;

/// The wall holds the group once the collapse's pile limit sends back at least this fraction
/// of the volume the push added: most of what the push brings then flows back at once.
pub const HELD_PILE_FRACTION: f64 = 0.5;

/// The wall holds the pushed group: the pile limit sent back at least
/// [`HELD_PILE_FRACTION`] of the `added_m3` the push brought (m³ both). Known as soon as the
/// pile limit has run, so a held step need not run the flow on heights it will undo.
pub fn held_by_pile(pile_moved_m3: f64, added_m3: f64) -> bool {
    pile_moved_m3 >= HELD_PILE_FRACTION * added_m3
}

/// Largest `β − θ` counted in the pile slope `tan(β − θ)`, rad (≈ 80°): keeps the tangent
/// finite as the pan turns past vertical; a slope of tan 80° ≈ 5.7 already lets the push pile
/// rice as steeply as the lattice can hold it.
pub const MAX_PAST_REPOSE_RAD: f64 = 1.4;

/// The sliding state of the group over the pan floor, carried from step to step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sliding {
    /// Sliding velocity of the group over the floor, pan frame (x, z), m/s.
    velocity_m_s: [f64; 2],
    /// Whether the group slides (static friction overcome, not yet braked to rest).
    sliding: bool,
    /// Force (unit, pan frame) under which the group last came to rest against a wall: it
    /// stays at rest until the force turns or grows by more than [`REST_TOLERANCE_RAD`].
    resting_under: Option<Vec3>,
}

impl Sliding {
    /// Whether the group neither slides nor keeps a velocity (a pan may then sleep).
    pub fn is_still(&self) -> bool {
        !self.sliding && self.velocity_m_s == [0.0, 0.0]
    }

    /// The thesis model's deformation surface: the group slides (static friction to start,
    /// kinetic friction while moving, 2.12's `F'_s`, `F'_k`), and the surface moves its
    /// centroid by the sliding distance this step, no further than the wall allows.
    ///
    /// Reading (differs from the print): the surface's direction `S` is that of the sliding
    /// *velocity*, not of the force as 2.3 and 2.4 have it. The force accelerates the velocity
    /// (and friction brakes it), so a group keeps sliding the way it moves while the force
    /// turns, and `S` follows the force only as the velocity does; the printed direction is
    /// `Model::ThesisStrict`'s.
    /// `plate_fraction` is the plate-shaped surface's (3.3.2) height relative to `b` (0 for
    /// reference [14]'s old model). Returns the push (`None`: the group does not move); `stats`
    /// gets the surface's figures.
    pub fn surface(
        &mut self,
        group: Group<'_>,
        force: Vec3,
        dt_s: f64,
        p: &Params,
        plate_fraction: f64,
        stats: &mut StepStats,
    ) -> Option<Push> {
        if self.still_resting_under(force) {
            stats.wall_share = 1.0; // still resting against the wall: it takes the push
            return None;
        }
        let u = self.slide_velocity(force, dt_s, p);
        let speed = libm::hypot(u[0], u[1]);
        self.velocity_m_s = u;
        if speed <= 0.0 {
            return None;
        }
        let dir = [u[0] / speed, u[1] / speed];
        let reaction = wall_reaction::pressed_contact(
            group.lattice,
            group.height_m,
            group.moments.volume_m3,
            dir,
            p.wall_gain,
            p.reach_m,
        );
        let a = wall_reaction::semi_major_radius(p.reach_m, reaction);
        if a <= 0.0 {
            self.velocity_m_s = [0.0, 0.0];
            stats.wall_share = 1.0;
            return None;
        }
        let mut surface = Surface {
            direction: dir,
            position_m: [
                group.moments.centroid_m[0] + dir[0] * a,
                group.moments.centroid_m[1] + dir[1] * a,
            ],
            semi_major_m: a,
            height_m: 0.0,
            half_length_m: 0.5 * p.cylinder_length_m,
            plate_fraction,
            plate_reach_m: p.reach_m,
        };
        let sm = deformation_surface::surface_moments(group.lattice, group.height_m, &surface);
        let pile_slope = pile_slope(p, force);
        let (b, lambda) =
            deformation_surface::plan(group.moments, &sm, &surface, speed * dt_s, pile_slope);
        // The plate never stands taller than H_m (3.3.2).
        if b * surface.plate_fraction > group.lattice.spacing_m {
            surface.plate_fraction = group.lattice.spacing_m / b;
        }
        surface.height_m = b;
        self.velocity_m_s = [u[0] * lambda, u[1] * lambda];
        stats.semi_major_m = a;
        stats.surface_height_m = b;
        stats.wall_share = 1.0 - lambda;
        stats.slide_speed_m_s = speed * lambda;
        if b <= 0.0 {
            return None;
        }
        let push = Push::of(group, surface);
        stats.centroid_shift_m = push.wanted_shift_m;
        Some(push)
    }

    /// Whether the group still rests against the wall: the force has not turned by more than
    /// [`REST_TOLERANCE_RAD`] from the one it came to rest under (else the latch opens).
    fn still_resting_under(&mut self, force: Vec3) -> bool {
        if let Some(rest) = self.resting_under {
            let unit = force * (1.0 / force.length());
            if unit.dot(rest) >= libm::cos(REST_TOLERANCE_RAD) {
                return true;
            }
            self.resting_under = None;
        }
        false
    }

    /// The sliding velocity at the end of this step, pan frame (x, z), m/s: the drive (the
    /// force along the floor) accelerates it past static friction, kinetic friction brakes it
    /// (2.12's `F'_s`, `F'_k`); updates whether the group slides.
    fn slide_velocity(&mut self, force: Vec3, dt_s: f64, p: &Params) -> [f64; 2] {
        let press = -force.y; // normal part: presses the rice onto the floor
        let drive = [force.x, force.z];
        let drive_len = libm::hypot(drive[0], drive[1]);
        let (static_limit, kinetic) = (p.mu_static * press.max(0.0), p.mu_kinetic * press.max(0.0));
        if !self.sliding && drive_len > static_limit {
            self.sliding = true;
        }
        if !self.sliding {
            return [0.0, 0.0];
        }
        let u = self.velocity_m_s;
        let u = [u[0] + drive[0] * dt_s, u[1] + drive[1] * dt_s];
        let speed = libm::hypot(u[0], u[1]);
        let brake = kinetic * dt_s;
        if speed <= brake {
            self.sliding = drive_len > static_limit;
            [0.0, 0.0]
        } else {
            let s = (speed - brake) / speed;
            [u[0] * s, u[1] * s]
        }
    }

    /// The rest against the wall, judged on the whole step: once the repose collapse's pile
    /// limit sends back at least [`HELD_PILE_FRACTION`] of what the push added, or the push
    /// and the collapse together move the centroid by no more than [`REST_SHIFT_FRACTION`] of
    /// what the surface alone would have (`push.wanted_shift_m`), the rice rests against the
    /// wall: the group stops and stays at rest until the force turns by more than
    /// [`REST_TOLERANCE_RAD`] (the resting latch in [`Sliding::surface`]), and this returns
    /// `true`: the caller undoes the step (only the collapse runs).
    ///
    /// This, not 2.6–2.11, is what stops the rice in the default model: in a serving of
    /// 0.8 L tilted to 30° the pressed contact leaves `a` ≈ 0.051 m of `T` = 0.060 m on the
    /// last moving step, and with no wall reaction at all (`wall_gain` = 0) the rice stops
    /// as soon (tests/lattice_model.rs). The printed `a → 0` is `Model::ThesisStrict`'s.
    /// `height_m` are the heights after the push and the collapse; `stats` gets the step's
    /// real shift, or the figures of a group at rest.
    pub fn stop_at_wall(
        &mut self,
        lattice: &Lattice,
        height_m: &[f64],
        push: &Push,
        pile_moved_m3: f64,
        force: Vec3,
        stats: &mut StepStats,
    ) -> bool {
        let after = deformation_surface::moments(lattice, height_m);
        let (before, d) = (&push.before, push.surface.direction);
        let shift = (after.centroid_m[0] - before.centroid_m[0]) * d[0]
            + (after.centroid_m[1] - before.centroid_m[1]) * d[1];
        stats.centroid_shift_m = shift;
        // The wall holds the group once the pile limit sends back most of what the push brings.
        let held = held_by_pile(pile_moved_m3, push.added_m3);
        if shift > REST_SHIFT_FRACTION * push.wanted_shift_m && !held {
            return false;
        }
        self.velocity_m_s = [0.0, 0.0];
        self.sliding = false;
        self.resting_under = Some(force * (1.0 / force.length()));
        stats.wall_share = 1.0;
        stats.semi_major_m = 0.0;
        stats.slide_speed_m_s = 0.0;
        stats.centroid_shift_m = 0.0;
        true
    }
}

/// The rice a surface acts on: the pan's lattice, its heights (m, one per point) and their
/// moments.
#[derive(Clone, Copy, Debug)]
pub struct Group<'a> {
    pub lattice: &'a Lattice,
    pub height_m: &'a [f64],
    pub moments: &'a GroupMoments,
}

/// The group's push this step: the deformation surface as placed (its height `b` set), what
/// it adds and where it means to move the group.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Push {
    pub surface: Surface,
    /// Volume the surface adds before the volume correction takes it back, m³.
    pub added_m3: f64,
    /// How far the surface alone moves the group's centroid along `surface.direction`, m:
    /// the rest against the wall compares the step's real shift with it.
    pub wanted_shift_m: f64,
    /// The group's moments before the push.
    pub before: GroupMoments,
}

impl Push {
    /// The push of `surface` (its height `b` set) on `group`: the volume it adds (`b` times
    /// its moments' volume) and the shift it wants (`deformation_surface::effect`).
    pub fn of(group: Group<'_>, surface: Surface) -> Push {
        let b = surface.height_m;
        let sm = deformation_surface::surface_moments(group.lattice, group.height_m, &surface);
        Push {
            surface,
            added_m3: b * sm.volume_m2,
            wanted_shift_m: deformation_surface::effect(group.moments, &sm, &surface, b).shift_m,
            before: *group.moments,
        }
    }
}

/// The steepest slope (rise per metre moved) at which a sliding group may pile up against
/// a wall: a fraction of the drive left after kinetic friction (the drive counted up to
/// the angle of repose; past it the collapse, not the push, moves the rice), and past the
/// angle of repose the slope of boundary A, `tan(β − θ)`.
pub fn pile_slope(p: &Params, force: Vec3) -> f64 {
    let tilt = libm::atan2(libm::hypot(force.x, force.z), -force.y);
    let past_repose = libm::tan((tilt - p.repose_angle_rad).clamp(0.0, MAX_PAST_REPOSE_RAD));
    let drive_left =
        (libm::tan(tilt.min(p.repose_angle_rad)) - p.mu_kinetic).max(0.0) * p.pile_fraction;
    past_repose.max(drive_left) + PILE_SLACK
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heightfield::container::Container;
    use crate::heightfield::lattice::LatticeSpec;

    fn pan() -> Lattice {
        Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap()
    }

    /// One step of `s` on the group `h` (moments `g`) under `force` at the default parameters,
    /// the plate-shaped surface at `plate_fraction`: the push it placed (None while the group
    /// does not slide) and the step's statistics.
    fn slide_step(
        s: &mut Sliding,
        l: &Lattice,
        h: &[f64],
        g: &GroupMoments,
        force: Vec3,
        plate_fraction: f64,
    ) -> (Option<Push>, StepStats) {
        let mut stats = StepStats::default();
        let group = Group {
            lattice: l,
            height_m: h,
            moments: g,
        };
        let push = s.surface(
            group,
            force,
            DT,
            &Params::default(),
            plate_fraction,
            &mut stats,
        );
        (push, stats)
    }

    /// Per unit mass in the pan frame for a pan tilted by `deg` about z, lowering +x.
    fn tilted(deg: f64) -> Vec3 {
        let (s, c) = libm::sincos(deg.to_radians());
        Vec3::new(9.81 * s, -9.81 * c, 0.0)
    }

    /// A step against the wall for `stop_at_wall` to judge: the push and the collapse took
    /// the rice from the heights `h` (moments `before`) to `moved` under `force`.
    struct WallStep {
        lattice: Lattice,
        h: Vec<f64>,
        moved: Vec<f64>,
        before: GroupMoments,
        force: Vec3,
    }

    impl WallStep {
        fn new(lattice: Lattice, h: Vec<f64>, moved: Vec<f64>, force: Vec3) -> Self {
            let before = deformation_surface::moments(&lattice, &h);
            WallStep {
                lattice,
                h,
                moved,
                before,
                force,
            }
        }

        /// Rice piled against the +x wall of a pan tilted 30° towards it, and the same pile
        /// thinned at its uphill edge and thickened at the wall, so that its centroid lies
        /// further along +x.
        fn piled() -> Self {
            let l = pan();
            let h: Vec<f64> = (0..l.len())
                .map(|i| if l.x[i] > 0.08 { 0.02 } else { 0.0 })
                .collect();
            let mut moved = h.clone();
            for i in 0..l.len() {
                if l.x[i] > 0.08 && l.x[i] < 0.1 {
                    moved[i] -= 0.005;
                } else if l.x[i] > 0.14 {
                    moved[i] += 0.005 * 0.5;
                }
            }
            WallStep::new(l, h, moved, tilted(30.0))
        }

        /// How far the step moved the centroid along +x.
        fn shift_x(&self) -> f64 {
            deformation_surface::moments(&self.lattice, &self.moved).centroid_m[0]
                - self.before.centroid_m[0]
        }

        /// The rice before the step, as the surface sees it.
        fn group(&self) -> Group<'_> {
            Group {
                lattice: &self.lattice,
                height_m: &self.h,
                moments: &self.before,
            }
        }

        /// A sliding group, as `surface` leaves it after one step from `h` (from rest).
        fn sliding(&self) -> (Sliding, Push, StepStats) {
            let mut s = Sliding::default();
            let mut stats = StepStats::default();
            let push = s
                .surface(
                    self.group(),
                    self.force,
                    1.0 / 120.0,
                    &Params::default(),
                    0.0,
                    &mut stats,
                )
                .expect("a 30° tilt slides the group");
            assert!(!s.is_still());
            (s, push, stats)
        }

        /// Whether the group `s`, pushed by `push` this step, rests against the wall once
        /// the collapse's pile limit has sent back `sent_back_m3`.
        fn rests(
            &self,
            s: &mut Sliding,
            push: &Push,
            sent_back_m3: f64,
            stats: &mut StepStats,
        ) -> bool {
            s.stop_at_wall(
                &self.lattice,
                &self.moved,
                push,
                sent_back_m3,
                self.force,
                stats,
            )
        }
    }

    /// Step of the kinematics tests, s.
    const DT: f64 = 1.0 / 120.0;
    const G: f64 = 9.81;

    /// Per unit mass in the pan frame for a pan tilted by `deg`, its floor lowered towards
    /// the azimuth `toward_deg` (0: +x, 90: +z).
    fn tilted_toward(deg: f64, toward_deg: f64) -> Vec3 {
        let (s, c) = libm::sincos(deg.to_radians());
        let (sa, ca) = libm::sincos(toward_deg.to_radians());
        Vec3::new(G * s * ca, -G * c, G * s * sa)
    }

    /// A block on a slope `β` with kinetic friction: `g (sin β − μ_k cos β)`, m/s².
    fn block_acceleration(deg: f64, mu_kinetic: f64) -> f64 {
        let (s, c) = libm::sincos(deg.to_radians());
        G * (s - mu_kinetic * c)
    }

    /// A 2 cm mound of radius 4 cm in the middle of the pan: far from every wall.
    fn mound(l: &Lattice) -> Vec<f64> {
        (0..l.len())
            .map(|i| {
                if libm::hypot(l.x[i], l.z[i]) < 0.04 {
                    0.02
                } else {
                    0.0
                }
            })
            .collect()
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1e-300)
    }

    /// The pile limit's test of the rest (HELD_PILE_FRACTION): a step whose collapse sends
    /// back half of what the push added stops the group, even though its centroid moved on as
    /// far as the surface alone wanted; one that sends back less does not.
    #[test]
    fn group_stops_against_the_wall_once_the_pile_limit_sends_back_half_the_push() {
        let step = WallStep::piled();
        for (sent_back, stops) in [(0.6, true), (0.5, true), (0.4, false)] {
            let (mut s, mut push, mut stats) = step.sliding();
            push.wanted_shift_m = step.shift_x(); // all it wanted
            let held = step.rests(&mut s, &push, sent_back * push.added_m3, &mut stats);
            assert_eq!(held, stops, "sent back {sent_back} of the push");
            assert_eq!(s.is_still(), stops);
            if stops {
                assert_eq!(
                    (stats.wall_share, stats.semi_major_m, stats.centroid_shift_m),
                    (1.0, 0.0, 0.0)
                );
            }
        }
    }

    /// The shift's test of the rest (REST_SHIFT_FRACTION): with nothing sent back, a step
    /// that moves the centroid by a twentieth of what the surface alone would have moved
    /// stops the group; one that moves it by half keeps it sliding.
    #[test]
    fn group_stops_against_the_wall_once_the_step_moves_it_a_tenth_of_the_slide_or_less() {
        let step = WallStep::piled();
        let shift = step.shift_x();
        assert!(shift > 0.0);
        for (fraction, stops) in [(0.05, true), (0.5, false)] {
            let (mut s, mut push, mut stats) = step.sliding();
            push.wanted_shift_m = shift / fraction; // what the surface alone would have moved
            let held = step.rests(&mut s, &push, 0.0, &mut stats);
            assert_eq!(held, stops, "moved {fraction} of the slide");
            if !stops {
                assert_eq!(
                    stats.centroid_shift_m, shift,
                    "reports the step's real shift"
                );
            }
        }
    }

    /// The resting latch (REST_TOLERANCE_RAD): a group at rest against the wall places no
    /// surface while the force stays within half a degree of the one it stopped under, even
    /// past static friction, and slides again once the force turns further.
    #[test]
    fn group_at_rest_against_the_wall_slides_again_only_once_the_force_turns_half_a_degree() {
        let step = WallStep::piled();
        let (mut s, push, mut stats) = step.sliding();
        assert!(step.rests(&mut s, &push, push.added_m3, &mut stats));
        let p = Params::default();
        let mut slide = |deg: f64| {
            let mut stats = StepStats::default();
            let placed = s.surface(step.group(), tilted(deg), 1.0 / 120.0, &p, 0.0, &mut stats);
            (placed.is_some(), stats.wall_share)
        };
        assert_eq!(slide(30.0), (false, 1.0), "same force: still at rest");
        assert_eq!(slide(30.4), (false, 1.0), "turned 0.4°: still at rest");
        assert!(slide(31.0).0, "turned 1°: slides again");
    }

    /// The step's shift is measured along the surface's direction, whatever it is: a pile in
    /// the (+x, +z) quadrant grown further along the diagonal moves its centroid by
    /// `(Δx + Δz)/√2` along `S = (1, 1)/√2`, which `stop_at_wall` reports (and, being all the
    /// surface wanted, keeps the group sliding).
    #[test]
    fn rest_test_measures_the_shift_along_the_sliding_direction() {
        let l = pan();
        let h: Vec<f64> = (0..l.len())
            .map(|i| if l.x[i] + l.z[i] > 0.12 { 0.01 } else { 0.0 })
            .collect();
        let moved: Vec<f64> = (0..l.len())
            .map(|i| h[i] + if l.x[i] + l.z[i] > 0.16 { 0.01 } else { 0.0 })
            .collect();
        let step = WallStep::new(l, h, moved, Vec3::new(1.0, -9.0, 1.0));
        let (before, after) = (
            step.before,
            deformation_surface::moments(&step.lattice, &step.moved),
        );
        let c = core::f64::consts::FRAC_1_SQRT_2;
        let expected = ((after.centroid_m[0] - before.centroid_m[0])
            + (after.centroid_m[1] - before.centroid_m[1]))
            * c;
        assert!(expected > 0.005 && before.centroid_m[1] > 0.05);
        let push = Push {
            surface: Surface {
                direction: [c, c],
                ..Default::default()
            },
            added_m3: 1e-4,
            wanted_shift_m: expected,
            before: step.before,
        };
        let mut stats = StepStats::default();
        let held = step.rests(&mut Sliding::default(), &push, 0.0, &mut stats);
        assert!(!held);
        assert!(
            (stats.centroid_shift_m - expected).abs() < 1e-12,
            "{} vs {expected}",
            stats.centroid_shift_m
        );
    }

    /// The pile slope, by hand (μ_k = 0.30, θ = 35°, pile_fraction 0.5, PILE_SLACK 0.005):
    /// below θ, half the drive left after kinetic friction, `(tan β − μ_k)/2`, or none when
    /// friction takes it all; past θ, the larger of that (counted up to θ) and boundary A's
    /// `tan(β − θ)`; plus the slack.
    #[test]
    fn pile_slope_is_the_drive_left_after_kinetic_friction_or_past_repose_boundary_a_slope() {
        let p = Params {
            pile_fraction: 0.5,
            ..Default::default()
        };
        let at = |deg: f64| pile_slope(&p, tilted(deg));
        let t = |deg: f64| deg.to_radians().tan();
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert!(close(at(10.0), PILE_SLACK), "{}", at(10.0));
        assert!(
            close(at(30.0), (t(30.0) - 0.30) * 0.5 + PILE_SLACK),
            "{}",
            at(30.0)
        );
        // 40°: tan 5° = 0.087 < (tan 35° − 0.30)/2 = 0.200
        assert!(
            close(at(40.0), (t(35.0) - 0.30) * 0.5 + PILE_SLACK),
            "{}",
            at(40.0)
        );
        // 60°: tan 25° = 0.466 > 0.200
        assert!(close(at(60.0), t(25.0) + PILE_SLACK), "{}", at(60.0));
    }

    /// On an open floor the group slides like a block with kinetic friction (2.12's
    /// `F − F'_k`, our reading of it as the drive of the sliding velocity): from rest at
    /// β = 30°, its speed after `n` steps is `n dt g (sin β − μ_k cos β)`, along the slope
    /// (`S`, whichever way the pan is tilted: +x, −z, the diagonal), the surface sits at
    /// `D = G + S a` (2.5) with `a = T` at first (2.11, nothing presses into a wall), the wall takes
    /// nothing, and the centroid moves by the speed × dt each step, so that after 0.1 s it
    /// has gone the block's `½ a t²` (to the step's O(dt): semi-implicit Euler).
    #[test]
    fn slide_on_an_open_floor_gains_speed_like_a_block_with_kinetic_friction() {
        let l = pan();
        let p = Params::default();
        let acc = block_acceleration(30.0, p.mu_kinetic);
        for toward in [0.0, -90.0, 135.0] {
            let force = tilted_toward(30.0, toward);
            let (sa, ca) = libm::sincos(f64::to_radians(toward));
            let slope = [ca, sa];
            let mut h = mound(&l);
            let start = deformation_surface::moments(&l, &h);
            let mut s = Sliding::default();
            let steps = 12;
            for n in 1..=steps {
                let g = deformation_surface::moments(&l, &h);
                let (pushed, stats) = slide_step(&mut s, &l, &h, &g, force, 0.0);
                let Push {
                    surface,
                    added_m3: added,
                    ..
                } = pushed.expect("30° is past static friction");
                let speed = n as f64 * DT * acc;
                let at = format!("toward {toward}°, step {n}");
                assert!(
                    close(stats.slide_speed_m_s, speed, 1e-12),
                    "{at}: {stats:?}"
                );
                assert!(!s.is_still(), "{at}");
                assert_eq!(stats.wall_share, 0.0, "{at}");
                if n == 1 {
                    // No rice at the wall yet; later the cylinder's ends (it spans the pan)
                    // leave a trace there, which shortens `a` by a few µm.
                    assert_eq!(surface.semi_major_m, p.reach_m, "{at}");
                }
                for k in 0..2 {
                    let d = g.centroid_m[k] + slope[k] * surface.semi_major_m;
                    assert!(
                        (surface.position_m[k] - d).abs() < 1e-12,
                        "{at}: {surface:?}"
                    );
                }
                assert_eq!(surface.half_length_m, 0.5 * p.cylinder_length_m, "{at}");
                for k in 0..2 {
                    assert!(
                        (surface.direction[k] - slope[k]).abs() < 1e-12,
                        "{at}: {surface:?}"
                    );
                }
                crate::slide::volume_correction::add_and_correct(
                    &l,
                    &mut h,
                    &surface,
                    g.volume_m3,
                    added,
                    start.volume_m3,
                );
                let moved = deformation_surface::moments(&l, &h).centroid_m;
                let (dx, dz) = (moved[0] - g.centroid_m[0], moved[1] - g.centroid_m[1]);
                let along = dx * slope[0] + dz * slope[1];
                let across = dx * slope[1] - dz * slope[0];
                assert!((along - speed * DT).abs() < 1e-9, "{at}: moved {along} m");
                // Across: only the lattice's asymmetry about a diagonal (≈ 1e-3 of along).
                assert!(
                    across.abs() < 2e-3 * along,
                    "{at}: moved {across} m across the slope"
                );
                assert!((stats.centroid_shift_m - along).abs() < 1e-9, "{at}");
            }
            let end = deformation_surface::moments(&l, &h).centroid_m;
            let gone = (end[0] - start.centroid_m[0]) * slope[0]
                + (end[1] - start.centroid_m[1]) * slope[1];
            let t = steps as f64 * DT;
            assert!(
                (gone - 0.5 * acc * t * t).abs() <= 0.5 * acc * t * DT + 1e-9,
                "toward {toward}°: went {gone} m in {t} s, a block {} m",
                0.5 * acc * t * t
            );
        }
    }

    /// Static friction starts the slide (2.12: nothing moves while `F < F'_s`): at 18°
    /// (tan 18° = 0.325, between μ_k = 0.30 and μ_s = 0.36) a group at rest stays at rest,
    /// though kinetic friction alone could not hold it; at 21° it slides from the first step
    /// at the block's speed `dt g (sin β − μ_k cos β)`.
    #[test]
    fn group_at_rest_starts_to_slide_only_past_static_friction() {
        let l = pan();
        let h = mound(&l);
        let g = deformation_surface::moments(&l, &h);
        let p = Params::default();
        assert!(p.mu_kinetic < f64::tan(18f64.to_radians()));
        assert!(f64::tan(18f64.to_radians()) < p.mu_static);
        let mut s = Sliding::default();
        for _ in 0..10 {
            let (placed, stats) = slide_step(&mut s, &l, &h, &g, tilted(18.0), 0.0);
            assert!(placed.is_none() && s.is_still(), "{s:?}");
            assert_eq!(stats.slide_speed_m_s, 0.0);
        }
        let (pushed, stats) = slide_step(&mut s, &l, &h, &g, tilted(21.0), 0.0);
        assert!(pushed.is_some());
        let speed = DT * block_acceleration(21.0, p.mu_kinetic);
        assert!(close(stats.slide_speed_m_s, speed, 1e-12), "{stats:?}");
    }

    /// A slide braked to a standstill is still (the pan may sleep) unless the force beats
    /// static friction: on a level floor a group sliding at 0.1 m/s stops within a block's
    /// stopping time `v / (μ_k g)` and stays still; with no force at all (no weight, no
    /// friction, no drive) a group with no velocity is still; but a group sliding uphill on
    /// a 30° slope that the step brakes exactly to zero is not still — it slides down from
    /// the next step at the block's speed.
    #[test]
    fn braked_slide_is_still_unless_the_force_beats_static_friction() {
        let l = pan();
        let h = mound(&l);
        let g = deformation_surface::moments(&l, &h);
        let p = Params::default();
        let step = |s: &mut Sliding, force: Vec3| slide_step(s, &l, &h, &g, force, 0.0).0.is_some();
        let level = Vec3::new(0.0, -G, 0.0);
        let mut s = Sliding {
            velocity_m_s: [0.06, 0.08],
            sliding: true,
            resting_under: None,
        };
        let stopping_steps = (0.1 / (p.mu_kinetic * G * DT)).ceil() as usize;
        let moving = (0..stopping_steps + 1)
            .take_while(|_| step(&mut s, level))
            .count();
        assert!(moving < stopping_steps, "slid {moving} steps");
        assert!(s.is_still(), "{s:?}");
        for _ in 0..5 {
            assert!(!step(&mut s, level) && s.is_still());
        }

        let mut s = Sliding {
            velocity_m_s: [0.0, 0.0],
            sliding: true,
            resting_under: None,
        };
        assert!(!step(&mut s, Vec3::new(0.0, 0.0, 0.0)));
        assert!(s.is_still(), "{s:?}");

        let force = tilted(30.0);
        let mut s = Sliding {
            velocity_m_s: [-force.x * DT, 0.0],
            sliding: true,
            resting_under: None,
        };
        assert!(!step(&mut s, force));
        assert_eq!(s.velocity_m_s, [0.0, 0.0]);
        assert!(!s.is_still(), "the slope still drives it: {s:?}");
        let (pushed, stats) = slide_step(&mut s, &l, &h, &g, force, 0.0);
        assert!(pushed.is_some());
        let speed = DT * block_acceleration(30.0, p.mu_kinetic);
        assert!(close(stats.slide_speed_m_s, speed, 1e-12), "{stats:?}");
    }

    /// The plate-shaped surface (3.3.2) never stands taller than one grain, `H_m` (the
    /// lattice spacing): a full pan of 5 cm sliding at 2 m/s wants a surface `b` ≈ 3 cm, and
    /// the plate (fraction 1 of `b`) it adds ahead of the bump stands exactly `H_m` tall; a
    /// 2 cm layer at 1 m/s wants `b` ≈ 6 mm, and its plate keeps its fraction 0.25 of `b`
    /// (1.4 mm, under `H_m`, though `b / 0.25` is not).
    #[test]
    fn plate_ahead_of_the_bump_stands_no_taller_than_one_grain() {
        let l = pan();
        for (depth, speed, fraction, capped) in [(0.05, 2.0, 1.0, true), (0.02, 1.0, 0.25, false)] {
            let h = vec![depth; l.len()];
            let g = deformation_surface::moments(&l, &h);
            let mut s = Sliding {
                velocity_m_s: [speed, 0.0],
                sliding: true,
                resting_under: None,
            };
            let (pushed, _) = slide_step(&mut s, &l, &h, &g, tilted(30.0), fraction);
            let Push { surface, .. } = pushed.expect("slides");
            let b = surface.height_m;
            // A point on the plate: past the half-ellipse, within the plate's reach.
            let along = surface.semi_major_m + 0.5 * surface.plate_reach_m;
            let plate =
                b * surface.unit_height(surface.position_m[0] + along, surface.position_m[1]);
            let at = format!("{depth} m at {speed} m/s: b = {b}, plate {plate}");
            if capped {
                assert!(b * fraction > l.spacing_m, "{at}");
                assert!((plate - l.spacing_m).abs() < 1e-15, "{at}");
            } else {
                assert!(
                    b * fraction < l.spacing_m && b / fraction > l.spacing_m,
                    "{at}"
                );
                assert_eq!(plate, b * fraction, "{at}");
            }
        }
    }

    /// When the push is cut to a share λ of the wanted motion (rice sliding at 1 m/s into a
    /// 4 cm layer against the +x wall), the group keeps that share of its speed: the slide
    /// speed reported is the velocity it carries into the next step, `λ` × the block's
    /// `v₀ + dt g (sin β − μ_k cos β)`, and `wall_share` is the refused `1 − λ`, in (0, 1).
    #[test]
    fn slide_cut_short_by_the_pile_keeps_only_the_share_of_speed_it_moved() {
        let l = pan();
        let p = Params::default();
        let h: Vec<f64> = (0..l.len())
            .map(|i| if l.x[i] > 0.08 { 0.04 } else { 0.0 })
            .collect();
        let g = deformation_surface::moments(&l, &h);
        let mut s = Sliding {
            velocity_m_s: [1.0, 0.0],
            sliding: true,
            resting_under: None,
        };
        let (pushed, stats) = slide_step(&mut s, &l, &h, &g, tilted(30.0), 0.0);
        pushed.expect("slides");
        let unbraked = 1.0 + DT * block_acceleration(30.0, p.mu_kinetic);
        let kept = libm::hypot(s.velocity_m_s[0], s.velocity_m_s[1]);
        assert!(
            stats.wall_share > 0.1 && stats.wall_share < 0.9,
            "{stats:?}"
        );
        assert!(
            close(kept, (1.0 - stats.wall_share) * unbraked, 1e-12),
            "{kept} {stats:?}"
        );
        assert_eq!(stats.slide_speed_m_s, kept);
        assert!(stats.centroid_shift_m < unbraked * DT, "{stats:?}");
    }
}
