//! Existence-probability particles (3.1–3.3, 3.3.3) and the layers of Figs 3.5 and 3.6: which
//! part of each point's rice is drawn as mesh and which as one particle of diameter `H_m`.
//!
//! - Zone 1 (`f > H_m`): with probability `P_h = min(|f_t − f_(t−1)| / H_m, 1)` (3.1) the top
//!   `H_m` is a particle and the mesh is drawn at `f − H_m`.
//! - Zone 2 (`f ≤ H_m`): with probability `P_l = f / H_m` (3.2) one particle lies on the
//!   floor and no mesh; the expected drawn volume is `f` (3.3).
//! - Between `M = K − H_m` and `K` (3.10) the top `H_m` is always a particle, so rice about to
//!   spill is already drawn as the particles that will leave.
//! - Stillness (3.3.3, reading): while a point's height changes by no more than the stillness
//!   threshold, last step's decision is kept, so resting rice does not flicker.
//!
//! `|f_t − f_(t−1)|` is taken per 1/60 s (the thesis's frame), so the look does not depend
//! on the step rate.

pub use crate::base::params::REFERENCE_FRAME_S;
use crate::base::rng;
use crate::heightfield::heap::{floor_depth_m, pick_kind, Heap, UNDECIDED};

/// Random stream of the particles' kinds (apart from the draw's own decisions, so that kinds
/// change no decision).
const KIND_STREAM: u64 = 0x6b69_6e64_0000_0000;

/// Settings of one draw.
#[derive(Clone, Copy, Debug)]
pub struct DrawSettings {
    pub seed: u64,
    /// Distinguishes this body's and this step's draws.
    pub stream: u64,
    pub dt_s: f64,
    /// Height change per 1/60 s below which a point is still, m.
    pub stillness_m: f64,
}

/// Decides every point's particle and writes the mesh heights and particle buffer.
pub fn draw(heap: &mut Heap, settings: &DrawSettings) {
    let h_m = heap.lattice.spacing_m;
    let rate = REFERENCE_FRAME_S / settings.dt_s;
    heap.ep_particles.clear();
    heap.ep_kind.clear();
    let n = heap.lattice.len();
    for i in 0..n {
        let f = heap.height_m[i];
        let change = (f - heap.previous_height_m[i]).abs() * rate;
        let k = heap.spill_boundary_m[i];
        let layer_b = f >= k - h_m && f > 0.0; // Figs 3.5, 3.6: top H_m always particles
        let decided = heap.drawn[i];
        let drawn = if layer_b {
            true
        } else if f <= 0.0 {
            false
        } else if decided != UNDECIDED && change <= settings.stillness_m {
            decided == 1 // 3.3.3: keep the decision while still
        } else {
            let p = if f > h_m {
                at_most_one(change / h_m)
            } else {
                f / h_m
            }; // 3.1, 3.2
            rng::uniform(settings.seed, settings.stream, i as u64) < p
        };
        heap.drawn[i] = if f <= 0.0 { UNDECIDED } else { drawn as u8 };
        let (mesh, particle_y) = if !drawn {
            (if f > h_m { f } else { 0.0 }, None)
        } else if f > h_m {
            (f - h_m, Some(f - 0.5 * h_m))
        } else {
            (0.0, Some(0.5 * h_m))
        };
        heap.mesh_height_m[i] = mesh as f32;
        if let Some(y) = particle_y {
            heap.ep_particles.extend_from_slice(&[
                heap.lattice.x[i] as f32,
                y as f32,
                heap.lattice.z[i] as f32,
                h_m as f32,
            ]);
            heap.ep_kind.push(kind_at(heap, i, settings));
        }
    }
}

/// The kind of point `i`'s particle: by chance in proportion to the shares of the upper layer
/// it is the top of (the whole column where there is no upper layer), with the point's own
/// fixed draw.
fn kind_at(heap: &Heap, i: usize, settings: &DrawSettings) -> u8 {
    let fields = &heap.fields;
    if fields.kinds.is_empty() {
        return 0;
    }
    let f = heap.height_m[i];
    let upper = f - floor_depth_m(f);
    let share = |k: usize| {
        if upper > 0.0 {
            (fields.content_m[k][i] - fields.floor_m[k][i]) / upper
        } else if f > 0.0 {
            fields.content_m[k][i] / f
        } else {
            0.0
        }
    };
    // One draw per point and body for the whole run (the low bits of the stream are the
    // body's): a point keeps its kind while its shares stay on the same side of it, so rice
    // at rest does not flicker between kinds.
    let u = rng::uniform(settings.seed, (settings.stream & 3) ^ KIND_STREAM, i as u64);
    pick_kind(&fields.kinds, share, u)
}

/// `x.min(1.0)` for the finite, non-negative ratio of 3.1: a compare, which WebAssembly runs
/// inline where `f64::min` becomes a call to `fmin`.
#[inline]
fn at_most_one(x: f64) -> f64 {
    if x < 1.0 {
        x
    } else {
        1.0
    }
}

/// The old model's drawing: the mesh at the full height and no particles.
pub fn draw_mesh_only(heap: &mut Heap) {
    heap.ep_particles.clear();
    heap.ep_kind.clear();
    for i in 0..heap.lattice.len() {
        heap.mesh_height_m[i] = heap.height_m[i] as f32;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heightfield::container::Container;
    use crate::heightfield::lattice::{Lattice, LatticeSpec};

    fn heap() -> Heap {
        let pan = Container::round_pan();
        let l = Lattice::new(&pan, LatticeSpec::Ring { rings: 10 }).unwrap();
        Heap::new(pan, l)
    }

    fn settings(stream: u64) -> DrawSettings {
        DrawSettings {
            seed: 42,
            stream,
            dt_s: REFERENCE_FRAME_S,
            stillness_m: 0.0,
        }
    }

    #[test]
    fn p_h_is_the_height_change_over_h_m_capped_at_one() {
        let mut h = heap();
        let hm = h.lattice.spacing_m;
        h.height_m.iter_mut().for_each(|f| *f = 3.0 * hm);
        h.previous_height_m
            .iter_mut()
            .for_each(|f| *f = 3.0 * hm - 0.25 * hm);
        let mut drawn = 0usize;
        let trials = 400;
        for t in 0..trials {
            h.drawn.iter_mut().for_each(|d| *d = UNDECIDED);
            draw(&mut h, &settings(t));
            drawn += h.ep_count();
        }
        let p = drawn as f64 / (trials as usize * h.lattice.len()) as f64;
        assert!((p - 0.25).abs() < 0.01, "P_h = {p}");
        // change ≥ H_m: always drawn, mesh at f − H_m
        h.previous_height_m.iter_mut().for_each(|f| *f = 0.5 * hm);
        draw(&mut h, &settings(9999));
        assert_eq!(h.ep_count(), h.lattice.len());
        assert!((h.mesh_height_m[0] as f64 - 2.0 * hm).abs() < 1e-6);
    }

    #[test]
    fn expected_drawn_volume_of_zone_2_particles_equals_the_height() {
        // 3.3: E = H_m · P_l = f. Fixed seed, 2000 draws of 331 points at f = 0.3 H_m:
        // the mean drawn height per point is within 2 % of f (≈ 6 standard errors).
        let mut h = heap();
        let hm = h.lattice.spacing_m;
        let f = 0.3 * hm;
        h.height_m.iter_mut().for_each(|x| *x = f);
        h.previous_height_m.clone_from(&h.height_m);
        let trials = 2000u64;
        let mut drawn_height = 0.0;
        for t in 0..trials {
            h.drawn.iter_mut().for_each(|d| *d = UNDECIDED);
            draw(&mut h, &settings(t));
            drawn_height += h.ep_count() as f64 * hm;
        }
        let mean = drawn_height / (trials as f64 * h.lattice.len() as f64);
        assert!((mean / f - 1.0).abs() < 0.02, "E = {mean}, f = {f}");
        assert!(
            h.mesh_height_m.iter().all(|&m| m == 0.0),
            "zone 2 draws no mesh"
        );
    }

    #[test]
    fn resting_rice_keeps_its_decisions() {
        let mut h = heap();
        let hm = h.lattice.spacing_m;
        h.height_m.iter_mut().for_each(|x| *x = 0.5 * hm);
        h.previous_height_m.clone_from(&h.height_m);
        let s = DrawSettings {
            stillness_m: 0.02 * hm,
            ..settings(1)
        };
        draw(&mut h, &s);
        let first = h.ep_particles.clone();
        for t in 2..50 {
            draw(&mut h, &DrawSettings { stream: t, ..s });
            assert_eq!(h.ep_particles, first, "no flicker at rest");
        }
    }

    #[test]
    fn rice_between_m_and_k_is_always_drawn_as_particles() {
        let mut h = heap();
        let hm = h.lattice.spacing_m;
        h.height_m.iter_mut().for_each(|x| *x = 3.0 * hm);
        h.previous_height_m.clone_from(&h.height_m);
        h.spill_boundary_m.iter_mut().for_each(|k| *k = 3.5 * hm); // M = 2.5 H_m < f ≤ K
        draw(&mut h, &settings(3));
        assert_eq!(h.ep_count(), h.lattice.len());
    }
}
