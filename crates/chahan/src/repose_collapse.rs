//! Repose collapse (extension; thesis chapter 5, model.md §7.2): no slope of the rice surface
//! may stand steeper than `tan θ` against the effective horizontal — the plane normal to the
//! force per unit mass (gravity minus the pan's acceleration) in the pan frame. Material above
//! that slope moves downhill to the neighbouring point, pair by pair, conserving volume
//! exactly (what one point loses its neighbour gains), as in heightfield sand (Sumner et al.
//! 1999). Relaxation sweeps run until no pair exceeds the slope by more than a tolerance, so
//! the result does not depend on the step rate; each sweep is linear in the lattice.

use crate::lattice::Lattice;
use crate::math::Vec3;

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

/// Relaxes `height_m` so that between neighbours `|e_i − e_j| ≤ tan θ · h_ij`, with
/// `e = −ĝ · (x, f, z)` the elevation along the effective vertical and `h_ij` their
/// horizontal separation. `force` is the force per unit mass in the pan frame (m/s²).
#[allow(clippy::too_many_arguments)] // the stage's inputs, each named at the call
pub fn collapse(
    lattice: &Lattice,
    height_m: &mut [f64],
    force: Vec3,
    repose_angle_rad: f64,
    tolerance_m: f64,
    max_sweeps: u32,
    pile: Option<PileLimit<'_>>,
    mut overflow: Option<Overflow<'_>>,
) -> CollapseStats {
    let f_len = force.length();
    let mut stats = CollapseStats::default();
    if f_len <= 0.0 {
        return stats;
    }
    let g = force * (1.0 / f_len); // effective "down"
    if -g.y < 0.05 {
        return stats; // pan on its side or upside down: the spill boundary empties it
    }
    let sin2 = libm::sin(repose_angle_rad) * libm::sin(repose_angle_rad);
    let c = g.y; // < 0: a metre of height is `−c` metres of elevation
    let rise = if -c > 0.05 { -c } else { 0.05 }; // (−c).max(0.05), for the fallback below
    for sweep in 0..max_sweeps {
        let mut worst = 0.0f64;
        let mut moved = 0.0;
        let mut pile_moved = 0.0;
        let mut changed = false; // did this sweep write any height?
        let forward = sweep % 2 == 0;
        let n = lattice.pairs.len();
        for k in 0..n {
            let k = if forward { k } else { n - 1 - k };
            let [i, j] = lattice.pairs[k];
            let (i, j) = (i as usize, j as usize);
            let [dx, dz] = lattice.pair_offset[k];
            if let Some(pl) = pile {
                // pan-frame rise towards the wall ahead: f_ahead − f_behind ≤ slope · distance
                let ahead = dx * pl.direction[0] + dz * pl.direction[1];
                let (back, front, dist) = if ahead >= 0.0 {
                    (i, j, ahead)
                } else {
                    (j, i, -ahead)
                };
                let had = pl.before_m[front] - pl.before_m[back];
                let over = height_m[front] - height_m[back] - had.max(pl.slope * dist);
                if over > tolerance_m * 0.5 {
                    let delta = (0.5 * over).min(height_m[front]);
                    changed = true;
                    height_m[front] -= delta;
                    height_m[back] += delta;
                    moved += delta;
                    pile_moved += delta;
                    if over > worst {
                        worst = over;
                    }
                }
            }
            // Segment from surface point i to j: (dx, u, dz) with u = f_j − f_i. Its drop along
            // ĝ is a + c·u; it stands at θ when (a + c u)² = sin²θ (d² + u²).
            let a = dx * g.x + dz * g.z;
            let d2 = dx * dx + dz * dz;
            let u = height_m[j] - height_m[i];
            let drop = a + c * u; // e_i − e_j
            let excess = drop * drop - sin2 * (d2 + u * u);
            if excess <= 0.0 {
                continue;
            }
            // Elevation excess over the slope limit, for the convergence test. (sqrt and abs
            // are exact in IEEE 754, so the instructions give libm's bits; WebAssembly has no
            // libm intrinsics on stable Rust and would run libm's software square root.)
            let over = drop.abs() - (sin2 * (d2 + u * u)).sqrt();
            if over <= tolerance_m * 0.5 {
                continue;
            }
            let (from, to, sign) = if drop > 0.0 {
                (i, j, 1.0)
            } else {
                (j, i, -1.0)
            };
            if height_m[from] <= 0.0 {
                // Bare floor steeper than θ: nothing to move, so it does not count against
                // convergence (past the angle of repose the tilted floor itself is that steep).
                continue;
            }
            if over > worst {
                worst = over; // worst.max(over): both finite, over > 0
            }
            // Moving δ from `from` to `to` changes u by 2δ·sign; find the u' at the limit.
            let u_target =
                limit_root(a, c, sin2, d2, u, sign).unwrap_or_else(|| u + sign * over / rise);
            let mut delta = (0.5 * (u_target - u) * sign).clamp(0.0, height_m[from]);
            if let Some(o) = overflow.as_mut() {
                let room = non_negative(non_negative(o.boundary_m[to]) - height_m[to]);
                if delta > room {
                    changed = true;
                    // `to` fills up to its lip; what still stands too steep above `from` pours
                    // over it: lower `from` alone (u moves by δ·sign) until the slope is at θ.
                    height_m[from] -= room;
                    height_m[to] += room;
                    moved += room;
                    let u1 = height_m[j] - height_m[i];
                    let fallback = || u1 + sign * over / rise;
                    let target = limit_root(a, c, sin2, d2, u1, sign).unwrap_or_else(fallback);
                    let pour = ((target - u1) * sign).clamp(0.0, height_m[from]);
                    height_m[from] -= pour;
                    o.spilled_m3[to] += pour * o.cell_area_m2;
                    moved += pour;
                    delta = 0.0;
                }
            }
            if delta <= 0.0 {
                continue;
            }
            changed = true;
            height_m[from] -= delta;
            height_m[to] += delta;
            moved += delta;
        }
        stats.sweeps = sweep + 1;
        stats.sweeps_run = sweep + 1;
        stats.moved_m3 += moved * lattice.cell_area_m2;
        stats.pile_moved_m3 += pile_moved * lattice.cell_area_m2;
        stats.residual_m = worst;
        if worst <= tolerance_m {
            break;
        }
        if !changed {
            // A sweep that wrote nothing leaves the heights as they were, so every further
            // sweep would repeat it exactly (same pairs, same heights, same `worst`, nothing
            // moved): skip them and report what they would have.
            stats.sweeps = max_sweeps;
            break;
        }
    }
    stats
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

/// Lets rice that landed on a resting body (plate, counter) settle at its angle of repose under
/// plain gravity, if anything landed since it last settled (`heap.disturbed`).
pub fn settle_landed(heap: &mut crate::heap::Heap, params: &crate::params::Params) {
    if !heap.disturbed {
        return;
    }
    let down = Vec3::new(0.0, -params.gravity_m_s2, 0.0);
    let tol = params.collapse_tolerance_fraction * heap.lattice.spacing_m;
    let c = collapse(
        &heap.lattice,
        &mut heap.height_m,
        down,
        params.repose_angle_rad,
        tol,
        params.collapse_max_sweeps,
        None,
        None,
    );
    heap.disturbed = c.residual_m > tol;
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
    use crate::container::Container;
    use crate::lattice::LatticeSpec;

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
            collapse(&l, &mut h, down, theta, tol, 64, None, None);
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

    #[test]
    fn a_flat_layer_in_a_tilted_pan_flows_downhill_only_past_the_angle_of_repose() {
        let l = Lattice::new(&Container::round_pan(), LatticeSpec::Ring { rings: 10 }).unwrap();
        let theta = 35f64.to_radians();
        for (tilt_deg, moves) in [(30.0, false), (40.0, true)] {
            let t: f64 = f64::to_radians(tilt_deg);
            let force = Vec3::new(9.81 * t.sin(), -9.81 * t.cos(), 0.0);
            let mut h = vec![0.02; l.len()];
            let s = collapse(&l, &mut h, force, theta, 1e-7, 200, None, None);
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
