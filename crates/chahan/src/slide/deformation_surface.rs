//! The half-elliptic deformation surface (2.2–2.5, 2.12–2.15) and the plate-shaped surface
//! (3.3.2): where, how wide and how tall the bump is that moves the group along the force.
//!
//! Reading (model.md §3): `L` is the distance along `S` from `D = G + S a`, so the bump is a
//! half-ellipse (semi-axis `a` along `S`, height `b`) ahead of the centroid, extruded across
//! the force over the cylinder length. In the thesis model `b` is chosen so that, after the
//! volume correction, the centroid moves by the group's sliding speed × `dt` (the increments
//! scale with the time step), and no further than the rice's angle of repose lets it pile up
//! against a wall (see [`plan`]).

use crate::heightfield::lattice::Lattice;

/// Bisection steps [`plan`] takes to find the largest allowed `b`: 2⁻⁴⁰ ≈ 1e-12 of the
/// wanted height, far below a rounding of the heights it adds.
const PLAN_BISECTIONS: u32 = 40;

/// Volume, centroid and height moment of the rice on a lattice (2.1, 2.2).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GroupMoments {
    /// `V = A_cell Σ f`, m³ (2.1).
    pub volume_m3: f64,
    /// `G = (1/V) A_cell Σ f m_ij`, m (2.2).
    pub centroid_m: [f64; 2],
    /// `A_cell Σ f² / 2`, m⁴: the height of the group's centre of mass times `V`, used to tell
    /// spreading (it falls) from piling up (it grows).
    pub height_moment_m4: f64,
}

pub fn moments(lattice: &Lattice, height_m: &[f64]) -> GroupMoments {
    let (mut v, mut mx, mut mz, mut q) = (0.0, 0.0, 0.0, 0.0);
    for i in 0..height_m.len() {
        let f = height_m[i];
        v += f;
        mx += f * lattice.x[i];
        mz += f * lattice.z[i];
        q += f * f;
    }
    let a = lattice.cell_area_m2;
    if v <= 0.0 {
        return GroupMoments::default();
    }
    GroupMoments {
        volume_m3: v * a,
        centroid_m: [mx / v, mz / v],
        height_moment_m4: 0.5 * q * a,
    }
}

/// A placed deformation surface.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Surface {
    /// Direction `S`, unit (x, z): the force's (2.3, 2.4) as printed (`Model::ThesisStrict`);
    /// the sliding velocity's in the default models (`sliding.rs`, our reading).
    pub direction: [f64; 2],
    /// Axis position `D = G + S a` (2.5), m.
    pub position_m: [f64; 2],
    /// Semi-major radius `a` along `S`, m (2.11).
    pub semi_major_m: f64,
    /// Semi-minor radius (height) `b`, m (2.12).
    pub height_m: f64,
    /// Half the cylinder length across `S`, m.
    pub half_length_m: f64,
    /// Plate height (3.3.2) relative to `b`; the plate reaches from `G` to `a + reach` ahead
    /// of `D`, and is capped at `H_m` by the caller.
    pub plate_fraction: f64,
    /// How far the plate reaches past the bump, m.
    pub plate_reach_m: f64,
}

impl Surface {
    /// Height the surface adds at (x, z) per metre of `b`: `Y/b` of 2.15 plus the plate.
    #[inline]
    pub fn unit_height(&self, x: f64, z: f64) -> f64 {
        let (dx, dz) = (x - self.position_m[0], z - self.position_m[1]);
        let along = dx * self.direction[0] + dz * self.direction[1];
        let across = dx * self.direction[1] - dz * self.direction[0];
        if across.abs() > self.half_length_m || along < -self.semi_major_m {
            return 0.0;
        }
        let a = self.semi_major_m;
        let ellipse = if along < a {
            let t = along / a;
            // 2.15 with L = |S·(P − D)| (2.14, reading); sqrt is exact (IEEE 754), so the
            // instruction gives libm's bits (WebAssembly would run libm's software root).
            (1.0 - t * t).sqrt()
        } else {
            0.0
        };
        let plate = if along <= a + self.plate_reach_m {
            self.plate_fraction
        } else {
            0.0
        };
        if ellipse > plate {
            ellipse
        } else {
            plate
        }
    }
}

/// Sums of the unit surface over the lattice: what the volume correction will do, known
/// before any height is touched.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SurfaceMoments {
    /// `A Σ Y/b`, m².
    pub volume_m2: f64,
    /// `A Σ (Y/b) m_ij`, m³.
    pub moment_m3: [f64; 2],
    /// `A Σ f Y/b`, m³.
    pub height_cross_m3: f64,
    /// `A Σ (Y/b)²`, m².
    pub square_m2: f64,
}

pub fn surface_moments(lattice: &Lattice, height_m: &[f64], s: &Surface) -> SurfaceMoments {
    let mut m = SurfaceMoments::default();
    for i in 0..height_m.len() {
        let y = s.unit_height(lattice.x[i], lattice.z[i]);
        if y > 0.0 {
            m.volume_m2 += y;
            m.moment_m3[0] += y * lattice.x[i];
            m.moment_m3[1] += y * lattice.z[i];
            m.height_cross_m3 += y * height_m[i];
            m.square_m2 += y * y;
        }
    }
    let a = lattice.cell_area_m2;
    m.volume_m2 *= a;
    m.moment_m3 = [m.moment_m3[0] * a, m.moment_m3[1] * a];
    m.height_cross_m3 *= a;
    m.square_m2 *= a;
    m
}

/// Outcome of adding the surface with height `b` and correcting the volume (2.16, 2.17),
/// computed from the sums alone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PushEffect {
    /// Distance the centroid moves along `S`, m.
    pub shift_m: f64,
    /// Change of the height moment, m⁴ (> 0: the group piles up).
    pub height_moment_change_m4: f64,
}

pub fn effect(group: &GroupMoments, sm: &SurfaceMoments, s: &Surface, b: f64) -> PushEffect {
    let v = group.volume_m3;
    let added = b * sm.volume_m2;
    let r = v / (v + added);
    let (gx, gz) = (group.centroid_m[0], group.centroid_m[1]);
    let ahead = sm.moment_m3[0] * s.direction[0] + sm.moment_m3[1] * s.direction[1]
        - sm.volume_m2 * (gx * s.direction[0] + gz * s.direction[1]);
    let shift = b * ahead / (v + added);
    let q_new =
        r * r * (group.height_moment_m4 + b * sm.height_cross_m3 + 0.5 * b * b * sm.square_m2);
    PushEffect {
        shift_m: shift,
        height_moment_change_m4: q_new - group.height_moment_m4,
    }
}

/// Chooses `b` for the thesis model: the height that moves the centroid by `target_shift_m`,
/// reduced (by bisection on the closed form of [`effect`]) until the group piles up no more
/// than `pile_slope` × V × shift — the slope the caller lets it pile at against the wall
/// (`crate::slide::sliding::pile_slope`: `tan(β − θ)` for a tilt `β` past the angle of repose `θ`;
/// below it not ~0 but `(tan β − μ_k) × pile_fraction`, the drive left after kinetic
/// friction; plus `PILE_SLACK` in both). Returns `(b, λ)` with `λ` ∈ [0, 1] the fraction of
/// the wanted motion this height-moment cap allowed.
pub fn plan(
    group: &GroupMoments,
    sm: &SurfaceMoments,
    s: &Surface,
    target_shift_m: f64,
    pile_slope: f64,
) -> (f64, f64) {
    if target_shift_m <= 0.0 || sm.volume_m2 <= 0.0 || group.volume_m3 <= 0.0 {
        return (0.0, 0.0);
    }
    let unit = effect(group, sm, s, 1.0);
    // shift(b) = b·ahead/(V + b·vol): solve for the wanted shift.
    let ahead = unit.shift_m * (group.volume_m3 + sm.volume_m2);
    let denom = ahead - target_shift_m * sm.volume_m2;
    let wanted = if denom > 0.0 {
        target_shift_m * group.volume_m3 / denom
    } else {
        f64::INFINITY
    };
    // Never add more than the group itself in one step.
    let cap = group.volume_m3 / sm.volume_m2;
    let b_full = wanted.min(cap);
    let allowed = |b: f64| {
        let e = effect(group, sm, s, b);
        e.shift_m > 0.0 && e.height_moment_change_m4 <= pile_slope * group.volume_m3 * e.shift_m
    };
    let b = if allowed(b_full) {
        b_full
    } else {
        let (mut lo, mut hi) = (0.0, b_full);
        for _ in 0..PLAN_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if allowed(mid) {
                lo = mid
            } else {
                hi = mid
            }
        }
        lo
    };
    let lambda = if wanted.is_finite() && wanted > 0.0 {
        (b / wanted).min(1.0)
    } else {
        0.0
    };
    (b, lambda)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heightfield::container::Container;
    use crate::heightfield::lattice::LatticeSpec;

    fn pan() -> Lattice {
        Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap()
    }

    #[test]
    fn centroid_of_rice_on_one_side_lies_on_that_side() {
        let l = pan();
        let h: Vec<f64> = (0..l.len())
            .map(|i| if l.x[i] > 0.05 { 0.01 } else { 0.0 })
            .collect();
        let g = moments(&l, &h);
        // 2.2 by hand: mean x of the points with x > 0.05
        let pts: Vec<usize> = (0..l.len()).filter(|&i| l.x[i] > 0.05).collect();
        let mean_x = pts.iter().map(|&i| l.x[i]).sum::<f64>() / pts.len() as f64;
        assert!((g.centroid_m[0] - mean_x).abs() < 1e-12);
        assert!(g.centroid_m[1].abs() < 1e-12);
        assert!((g.volume_m3 - 0.01 * l.cell_area_m2 * pts.len() as f64).abs() < 1e-15);
    }

    #[test]
    fn half_ellipse_has_height_b_at_its_axis_and_vanishes_at_a() {
        let s = Surface {
            direction: [1.0, 0.0],
            position_m: [0.0, 0.0],
            semi_major_m: 0.05,
            height_m: 0.0,
            half_length_m: 1.0,
            plate_fraction: 0.0,
            plate_reach_m: 0.0,
        };
        assert_eq!(s.unit_height(0.0, 0.0), 1.0);
        assert!((s.unit_height(0.03, 0.2) - 0.8).abs() < 1e-12); // √(1 − 0.6²), anywhere across
        assert_eq!(s.unit_height(0.051, 0.0), 0.0);
        assert_eq!(s.unit_height(0.0, 1.01), 0.0); // past the cylinder's length
    }

    #[test]
    fn planned_push_moves_the_centroid_by_the_wanted_shift_on_an_open_floor() {
        let l = pan();
        let h: Vec<f64> = (0..l.len())
            .map(|i| {
                if libm::hypot(l.x[i], l.z[i]) < 0.08 {
                    0.02
                } else {
                    0.0
                }
            })
            .collect();
        let g = moments(&l, &h);
        let s = Surface {
            direction: [1.0, 0.0],
            position_m: [g.centroid_m[0] + 0.05, 0.0],
            semi_major_m: 0.05,
            height_m: 0.0,
            half_length_m: 0.2,
            plate_fraction: 0.0,
            plate_reach_m: 0.0,
        };
        let sm = surface_moments(&l, &h, &s);
        let (b, lambda) = plan(&g, &sm, &s, 0.002, 0.0);
        assert_eq!(lambda, 1.0);
        let e = effect(&g, &sm, &s, b);
        assert!((e.shift_m - 0.002).abs() < 1e-12);
        // and applying it for real moves the centroid by the same amount
        let r = g.volume_m3 / (g.volume_m3 + b * sm.volume_m2);
        let moved: Vec<f64> = (0..l.len())
            .map(|i| r * (h[i] + b * s.unit_height(l.x[i], l.z[i])))
            .collect();
        let g2 = moments(&l, &moved);
        assert!((g2.centroid_m[0] - g.centroid_m[0] - 0.002).abs() < 1e-9);
        assert!((g2.volume_m3 / g.volume_m3 - 1.0).abs() < 1e-12);
    }

    #[test]
    fn push_into_rice_piled_against_a_wall_is_refused() {
        let l = pan();
        let h: Vec<f64> = (0..l.len())
            .map(|i| if l.x[i] > 0.10 { 0.04 } else { 0.0 })
            .collect();
        let g = moments(&l, &h);
        let s = Surface {
            direction: [1.0, 0.0],
            position_m: [g.centroid_m[0] + 0.05, 0.0],
            semi_major_m: 0.05,
            height_m: 0.0,
            half_length_m: 0.2,
            plate_fraction: 0.0,
            plate_reach_m: 0.0,
        };
        let sm = surface_moments(&l, &h, &s);
        let (b, lambda) = plan(&g, &sm, &s, 0.002, 0.0);
        assert!(lambda < 0.05 && b >= 0.0, "λ = {lambda}");
    }
}
