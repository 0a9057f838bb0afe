//! The rice on one body (pan, plate or counter): its heightfield and what is drawn of it.

use crate::heightfield::container::Container;
use crate::heightfield::lattice::Lattice;

/// Heights below this are snapped to zero, m: keeps f64 heights far from subnormals (which
/// are slow in WebAssembly) while losing at most floor area × 1e-12 m³ until the next volume
/// correction restores it.
pub const HEIGHT_EPSILON_M: f64 = 1e-12;

/// Drawn state of a lattice point's existence-probability particle (3.3.3).
pub const UNDECIDED: u8 = 2;

/// Most conserved fields a simulation carries on its rice (ingredients' shares, heat, a
/// tracer): rice off a heightfield (a particle, an airborne column) carries them inline.
pub const MAX_FIELDS: usize = 8;

/// What a parcel of rice off a heightfield carries of each field, in the field's unit × m³
/// (entries past the simulation's field count stay 0).
pub type Content = [f64; MAX_FIELDS];

/// `share` of `content` (what that share of a parcel's volume carries).
#[inline]
pub fn portion(content: &Content, share: f64) -> Content {
    content.map(|c| c * share)
}

/// Conserved fields that ride on the rice of one body, the one per-point store that every
/// stage moves with the volume it moves (the heights themselves stay in `Heap::height_m`).
///
/// Each field keeps its *content* at every point, in the field's unit × m of rice height
/// (content per unit floor area), so that its total on the body is `A_cell Σ_i content` and
/// its value at a point (a share, a specific energy) is `content / height`. A stage that moves
/// height `δ` from point `i` to `j` moves the share `δ / f_i` of every field's content with it
/// ([`Fields::move_share`]): the value of what moves is its source's. Totals are therefore
/// conserved to rounding, and every value stays within the range of the values it was mixed
/// from. With no field registered every method returns at once.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Fields {
    /// `content_m[f][i]`: field `f` at point `i`, unit × m.
    pub content_m: Vec<Vec<f64>>,
    /// `carry_m3[f][i]`: field `f` in the rice waiting at point `i`'s spill boundary
    /// (`Heap::spill_carry_m3`), unit × m³.
    pub carry_m3: Vec<Vec<f64>>,
    /// The content at the start of a Jacobi pass (`repose_collapse::flow`), unit × m.
    snapshot_m: Vec<Vec<f64>>,
}

impl Fields {
    /// Number of fields registered.
    #[inline]
    pub fn count(&self) -> usize {
        self.content_m.len()
    }
    /// Registers a field with `content_m` at each point (unit × m); refused past [`MAX_FIELDS`].
    pub fn push(&mut self, content_m: Vec<f64>) -> Result<usize, String> {
        if self.count() >= MAX_FIELDS {
            return Err(format!("at most {MAX_FIELDS} fields can ride on the rice"));
        }
        self.carry_m3.push(vec![0.0; content_m.len()]);
        self.content_m.push(content_m);
        Ok(self.count() - 1)
    }
    /// Moves the share `share` (of 1) of point `from`'s content to point `to`.
    #[inline]
    pub fn move_share(&mut self, from: usize, to: usize, share: f64) {
        for c in &mut self.content_m {
            let moved = c[from] * share;
            c[from] -= moved;
            c[to] += moved;
        }
    }
    /// Moves the share `share` of point `from`'s content at the last [`Fields::snapshot`] to
    /// `to` (a Jacobi pass moves what each point held at its start).
    #[inline]
    pub fn move_snapshot_share(&mut self, from: usize, to: usize, share: f64) {
        for (c, s) in self.content_m.iter_mut().zip(&self.snapshot_m) {
            let moved = s[from] * share;
            c[from] -= moved;
            c[to] += moved;
        }
    }
    /// Keeps the content as it is now, for [`Fields::move_snapshot_share`].
    pub fn snapshot(&mut self) {
        self.snapshot_m.resize(self.count(), Vec::new());
        for (s, c) in self.snapshot_m.iter_mut().zip(&self.content_m) {
            s.clone_from(c);
        }
    }
    /// Takes the share `share` of point `i`'s content out of the heightfield, as unit × m³.
    #[inline]
    pub fn take_share(&mut self, i: usize, share: f64, cell_area_m2: f64) -> Content {
        let mut out = [0.0; MAX_FIELDS];
        for (o, c) in out.iter_mut().zip(&mut self.content_m) {
            let moved = c[i] * share;
            c[i] -= moved;
            *o = moved * cell_area_m2;
        }
        out
    }
    /// Puts `content` (unit × m³) on top of point `i`.
    #[inline]
    pub fn put(&mut self, i: usize, content: &Content, cell_area_m2: f64) {
        for (c, v) in self.content_m.iter_mut().zip(content) {
            c[i] += v / cell_area_m2;
        }
    }
    /// Moves the share `share` of point `i`'s content into its spill carry (3.11).
    #[inline]
    pub fn spill_share(&mut self, i: usize, share: f64, cell_area_m2: f64) {
        self.spill_share_into(i, i, share, cell_area_m2);
    }
    /// Moves the share `share` of point `from`'s content into point `to`'s spill carry (rice
    /// poured over `to`'s lip).
    #[inline]
    pub fn spill_share_into(&mut self, from: usize, to: usize, share: f64, cell_area_m2: f64) {
        for (c, k) in self.content_m.iter_mut().zip(&mut self.carry_m3) {
            let moved = c[from] * share;
            c[from] -= moved;
            k[to] += moved * cell_area_m2;
        }
    }
    /// Takes the share `share` of point `i`'s spill carry, as unit × m³.
    #[inline]
    pub fn take_carry_share(&mut self, i: usize, share: f64) -> Content {
        let mut out = [0.0; MAX_FIELDS];
        for (o, k) in out.iter_mut().zip(&mut self.carry_m3) {
            let moved = k[i] * share;
            k[i] -= moved;
            *o = moved;
        }
        out
    }
    /// Adds `content` (unit × m³) to point `i`'s spill carry.
    #[inline]
    pub fn add_to_carry(&mut self, i: usize, content: &Content) {
        for (k, v) in self.carry_m3.iter_mut().zip(content) {
            k[i] += v;
        }
    }
    /// Every field's total on this body: heightfield and carry, unit × m³.
    pub fn totals(&self, cell_area_m2: f64) -> Content {
        let mut out = [0.0; MAX_FIELDS];
        for (f, o) in out.iter_mut().enumerate().take(self.count()) {
            *o = cell_area_m2 * self.content_m[f].iter().sum::<f64>()
                + self.carry_m3[f].iter().sum::<f64>();
        }
        out
    }
    /// `count` fields, all empty, over `n` points (a body that joins a simulation whose
    /// rice carries fields: a new tool's heap).
    pub fn empty(count: usize, n: usize) -> Fields {
        Fields {
            content_m: vec![vec![0.0; n]; count],
            carry_m3: vec![vec![0.0; n]; count],
            snapshot_m: Vec::new(),
        }
    }
    /// Takes all the content out of the heightfield (not the carry), as unit × m³.
    pub fn take_all(&mut self, cell_area_m2: f64) -> Content {
        let mut out = [0.0; MAX_FIELDS];
        for (o, c) in out.iter_mut().zip(&mut self.content_m) {
            *o = cell_area_m2 * c.iter().sum::<f64>();
            c.iter_mut().for_each(|x| *x = 0.0);
        }
        out
    }
    /// Empties every field (the rice is gone or replaced).
    pub fn clear(&mut self) {
        for c in self.content_m.iter_mut().chain(&mut self.carry_m3) {
            c.iter_mut().for_each(|x| *x = 0.0);
        }
    }
    /// The slide's redistribution (the deformation surface added and the volume rescaled,
    /// 2.16, 2.17): each point that lost rice gives what it lost, at its own value, to one
    /// pool; each point that gained takes its gain at the pool's value (at the body's mean
    /// value if nothing was lost); if nothing was gained, the pool goes back to every point
    /// in proportion to its rice (a pure rescale keeps every value). The correction also
    /// restores rice that rounding and the snap below `HEIGHT_EPSILON_M` lost, so gains and
    /// losses differ by that much, and the fields follow the volume books there: what the
    /// correction restores carries the pool's value. Monotone; conservative to the volume
    /// books' own rounding; within the group it mixes (issue 18 carries the fields with the
    /// group's displacement instead).
    pub fn redistribute(&mut self, before_m: &[f64], after_m: &[f64]) {
        if self.count() == 0 {
            return;
        }
        let (mut gained, mut lost, mut total_before, mut total_after) = (0.0, 0.0, 0.0, 0.0);
        for (&b, &a) in before_m.iter().zip(after_m) {
            if a > b {
                gained += a - b;
            } else if b > 0.0 {
                lost += b - a;
            }
            total_before += b;
            total_after += a;
        }
        for c in &mut self.content_m {
            // The body's mean value, for gains when nothing was lost (before any is taken out).
            let mean = if lost == 0.0 && gained > 0.0 && total_before > 0.0 {
                c.iter().sum::<f64>() / total_before
            } else {
                0.0
            };
            let mut pool = 0.0;
            for i in 0..c.len() {
                let (b, a) = (before_m[i], after_m[i]);
                if a < b && b > 0.0 {
                    let out = c[i] * ((b - a) / b);
                    c[i] -= out;
                    pool += out;
                }
            }
            if gained > 0.0 {
                let value = if lost > 0.0 { pool / lost } else { mean };
                for i in 0..c.len() {
                    let (b, a) = (before_m[i], after_m[i]);
                    if a > b {
                        c[i] += value * (a - b);
                    }
                }
            } else if total_after > 0.0 && pool != 0.0 {
                for (x, &a) in c.iter_mut().zip(after_m) {
                    *x += pool * (a / total_after);
                }
            }
        }
    }
    /// Points whose rice is gone keep no content (a few ulps of it, at most).
    pub fn drop_where_empty(&mut self, height_m: &[f64]) {
        for c in &mut self.content_m {
            for (x, &h) in c.iter_mut().zip(height_m) {
                if h <= 0.0 {
                    *x = 0.0;
                }
            }
        }
    }
}

/// A heightfield of rice over one container's floor, with its render buffers.
#[derive(Clone, Debug)]
pub struct Heap {
    pub container: Container,
    pub lattice: Lattice,
    /// Height of rice `f(x_i, z_j)` at every lattice point, m (≥ 0, finite).
    pub height_m: Vec<f64>,
    /// Height at the end of the previous step, m (for `P_h`, 3.1, and stillness, 3.3.3).
    pub previous_height_m: Vec<f64>,
    /// Spill boundary `K_ij` of the last step, m (3.9); +∞ where nothing spills.
    pub spill_boundary_m: Vec<f64>,
    /// Rice standing above `K` that is still on its way to the rim, m of height (0 where none;
    /// `spill_boundary::drain_towards_rim`): the point is still spilling.
    pub spill_held_m: Vec<f64>,
    /// Existence-probability decision per point: 0 not drawn, 1 drawn, [`UNDECIDED`].
    pub drawn: Vec<u8>,
    /// Height at which to draw the mesh at each point, m (3.1, 3.2, Figs 3.5, 3.6).
    pub mesh_height_m: Vec<f32>,
    /// Existence-probability particles: x, y, z (body-local, m), diameter (m) each.
    pub ep_particles: Vec<f32>,
    /// Rice waiting to become free-fall particles at each point, m³ (3.11's fraction carried over).
    pub spill_carry_m3: Vec<f64>,
    /// Conserved fields riding on the rice (ingredients, heat), moved with it by every stage.
    pub fields: Fields,
    /// Set when rice was deposited and the heap must be relaxed again.
    pub disturbed: bool,
    /// Set once a packed block of sticky rice was served onto this body (the ladle's dome,
    /// `tool.rs`): its rice then settles at this steeper angle instead of the loose θ, rad.
    pub packed_repose_angle_rad: Option<f64>,
}

impl Heap {
    pub fn new(container: Container, lattice: Lattice) -> Heap {
        let n = lattice.len();
        Heap {
            container,
            lattice,
            height_m: vec![0.0; n],
            previous_height_m: vec![0.0; n],
            spill_boundary_m: vec![f64::INFINITY; n],
            spill_held_m: vec![0.0; n],
            drawn: vec![UNDECIDED; n],
            mesh_height_m: vec![0.0; n],
            ep_particles: Vec::with_capacity(4 * n),
            spill_carry_m3: vec![0.0; n],
            fields: Fields::default(),
            disturbed: true,
            packed_repose_angle_rad: None,
        }
    }

    /// Volume of rice in the heightfield, m³: `A_cell · Σ f` (2.1, area-weighted).
    pub fn volume_m3(&self) -> f64 {
        self.lattice.cell_area_m2 * self.height_m.iter().sum::<f64>()
    }

    /// Rice waiting at the spill boundary to leave as free-fall particles, m³.
    pub fn carry_m3(&self) -> f64 {
        self.spill_carry_m3.iter().sum()
    }

    /// Adds `volume_m3` of rice carrying `content` (unit × m³ of each field) at the lattice
    /// point nearest to (x, z).
    pub fn deposit(&mut self, x: f64, z: f64, volume_m3: f64, content: &Content) {
        let i = self.lattice.nearest(x, z);
        self.height_m[i] += volume_m3 / self.lattice.cell_area_m2;
        self.fields.put(i, content, self.lattice.cell_area_m2);
        self.disturbed = true;
    }

    /// Each field's value at every point (`content / height`; 0 where there is no rice).
    pub fn field_values(&self, field: usize) -> Vec<f64> {
        self.fields.content_m[field]
            .iter()
            .zip(&self.height_m)
            .map(|(&c, &h)| if h > 0.0 { c / h } else { 0.0 })
            .collect()
    }

    /// Number of existence-probability particles drawn this step.
    pub fn ep_count(&self) -> usize {
        self.ep_particles.len() / 4
    }
}

/// Moves height `dh_m` from point `from` to point `to` of a heightfield, with its share of
/// every field riding on it: the one pairwise move of every stage that moves rice point to
/// point (the flow's pairs, the pile limit, the tool's push, the old model's gathering).
#[inline]
pub fn transfer(height_m: &mut [f64], fields: &mut Fields, from: usize, to: usize, dh_m: f64) {
    if fields.count() > 0 && height_m[from] > 0.0 {
        fields.move_share(from, to, dh_m / height_m[from]);
    }
    height_m[from] -= dh_m;
    height_m[to] += dh_m;
}
