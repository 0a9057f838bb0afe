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

/// At most this many pieces a parcel landing on the plate or the counter is cut into
/// ([`Heap::deposit_rolling`]): a bound on the work for a parcel of any size; 64 pieces of
/// `½ tan θ · spacing` is a column of 28 cm on the plate's 1 cm lattice.
const MAX_LANDING_PIECES: f64 = 64.0;

/// `share` of `content` (what that share of a parcel's volume carries).
#[inline]
pub fn portion(content: &Content, share: f64) -> Content {
    content.map(|c| c * share)
}

/// Depth of the floor layer, m: about one cooked grain lying flat (a cooked japonica grain is
/// about 6 × 3 × 2.5 mm). The rice touching the floor is what a still pan leaves in place while
/// an avalanche runs over it and what heat reaches first; everything above it is one upper
/// layer (ARCHITECTURE.md, "Two layers", says why two).
pub const FLOOR_LAYER_M: f64 = 0.003;

/// Conserved fields that ride on the rice of one body, the one per-point store that every
/// stage moves with the volume it moves (the heights themselves stay in `Heap::height_m`).
///
/// Each field keeps its *content* at every point, in the field's unit × m of rice height
/// (content per unit floor area), so that its total on the body is `A_cell Σ_i content` and
/// its value at a point (a share, a specific energy) is `content / height`.
///
/// A column has two layers: the floor layer, the bottom `min(h, FLOOR_LAYER_M)` of it, and the
/// upper layer, the rest. `floor_m` keeps the floor layer's part of the content. Rice taken
/// from a point is taken from the top ([`Fields::take_top`]: the upper layer first) and rice
/// put on a point is put on top ([`Fields::put_top`]: it fills the floor layer first where the
/// column is thinner than it), so the stages that move the surface (the flow, the spill, a
/// tool's cut) leave the floor layer where it is, and a toss lands what flew on what stayed.
/// What moves carries its source layer's value, so totals are conserved to rounding and every
/// value stays within the range of the values it was mixed from. With no field registered
/// every method returns at once.
#[derive(Debug, Default, PartialEq)]
pub struct Fields {
    /// `content_m[f][i]`: field `f` in the whole column at point `i`, unit × m.
    pub content_m: Vec<Vec<f64>>,
    /// `floor_m[f][i]`: field `f` in the floor layer at point `i` (≤ the column's), unit × m.
    pub floor_m: Vec<Vec<f64>>,
    /// `carry_m3[f][i]`: field `f` in the rice waiting at point `i`'s spill boundary
    /// (`Heap::spill_carry_m3`), unit × m³.
    pub carry_m3: Vec<Vec<f64>>,
    /// The fields that are ingredients' shares, each with the kind its grains are drawn as
    /// (`mixing::ingredient::PRESETS`' index; 0 is rice): (field, kind).
    pub kinds: Vec<(usize, u8)>,
    /// Scratch of a Jacobi pass ([`Fields::apply_pass`]): what leaves each point (unit × m per
    /// field), what reaches it, and the heights that leave and arrive (m).
    pass: PassScratch,
}

/// The kind a grain is drawn as, by chance in proportion to the shares (`share(field)` for each
/// of `kinds`), with `u` uniform in [0, 1): the rice (0) takes what the ingredients leave.
#[inline]
pub fn pick_kind(kinds: &[(usize, u8)], share: impl Fn(usize) -> f64, u: f64) -> u8 {
    let mut sum = 0.0;
    for &(f, kind) in kinds {
        sum += share(f);
        if u < sum {
            return kind;
        }
    }
    0
}

/// Cloning copies the fields, not the scratch: a clone starts with its own empty scratch
/// and `clone_from` keeps the target's (a snapshot of the fields every step would otherwise
/// copy a `Content` per point twice over for nothing).
impl Clone for Fields {
    fn clone(&self) -> Fields {
        Fields {
            content_m: self.content_m.clone(),
            floor_m: self.floor_m.clone(),
            carry_m3: self.carry_m3.clone(),
            kinds: self.kinds.clone(),
            pass: PassScratch::default(),
        }
    }
    fn clone_from(&mut self, source: &Fields) {
        self.content_m.clone_from(&source.content_m);
        self.floor_m.clone_from(&source.floor_m);
        self.carry_m3.clone_from(&source.carry_m3);
        self.kinds.clone_from(&source.kinds);
    }
}

#[derive(Debug, Default)]
struct PassScratch {
    leaving: Vec<Content>,
    arriving: Vec<Content>,
    out_m: Vec<f64>,
    in_m: Vec<f64>,
    /// The points that give, and that receive, this pass (each once).
    donors: Vec<u32>,
    receivers: Vec<u32>,
}

impl PassScratch {
    /// Each point's outflow and inflow over `moves` (m of height), and the points that give
    /// and that receive (each once, in the order of their first move). `out_m` and `in_m`
    /// are all zero between passes (each is reset where it was used), so a pass costs what
    /// moves, not the lattice.
    fn tally(&mut self, moves: &[(u32, u32, f64)], n: usize) {
        let PassScratch {
            out_m,
            in_m,
            donors,
            receivers,
            ..
        } = self;
        for v in [&mut *out_m, &mut *in_m] {
            if v.len() != n {
                v.clear();
                v.resize(n, 0.0);
            }
        }
        donors.clear();
        receivers.clear();
        for &(from, to, m) in moves {
            if out_m[from as usize] == 0.0 {
                donors.push(from);
            }
            out_m[from as usize] += m;
            if in_m[to as usize] == 0.0 {
                receivers.push(to);
            }
            in_m[to as usize] += m;
        }
    }
}

/// Scratch is not state: two stores are equal when their fields are.
impl PartialEq for PassScratch {
    fn eq(&self, _: &PassScratch) -> bool {
        true
    }
}

/// The floor layer's depth in a column of height `h_m`, m.
#[inline]
pub fn floor_depth_m(h_m: f64) -> f64 {
    if h_m < FLOOR_LAYER_M {
        h_m
    } else {
        FLOOR_LAYER_M
    }
}

/// What a column of rice carries, split by layer (an airborne column keeps its layers), unit
/// × m³ of each field.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LayeredContent {
    /// The whole column.
    pub total: Content,
    /// Its floor layer (the rest is the upper layer).
    pub floor: Content,
}

impl Fields {
    /// Number of fields registered.
    #[inline]
    pub fn count(&self) -> usize {
        self.content_m.len()
    }
    /// Registers a field with `content_m` at each point (unit × m), the value the same through
    /// each column; refused past [`MAX_FIELDS`]. `height_m` is the body's rice.
    pub fn push(&mut self, content_m: Vec<f64>, height_m: &[f64]) -> Result<usize, String> {
        if self.count() >= MAX_FIELDS {
            return Err(format!("at most {MAX_FIELDS} fields can ride on the rice"));
        }
        self.carry_m3.push(vec![0.0; content_m.len()]);
        self.floor_m.push(
            content_m
                .iter()
                .zip(height_m)
                .map(|(&c, &h)| {
                    if h > 0.0 {
                        c * (floor_depth_m(h) / h)
                    } else {
                        0.0
                    }
                })
                .collect(),
        );
        self.content_m.push(content_m);
        Ok(self.count() - 1)
    }
    /// Takes the top `dh_m` of point `i`'s column (height `h_m` before): the upper layer first,
    /// then the floor layer. Returns what it carried, unit × m (per unit floor area).
    #[inline]
    pub fn take_top(&mut self, i: usize, h_m: f64, dh_m: f64) -> Content {
        let mut out = [0.0; MAX_FIELDS];
        self.take_top_into(i, h_m, dh_m, &mut out);
        out
    }

    /// [`Fields::take_top`] written into `out` (its first `count()` entries; the rest are
    /// left as they are): no `Content` to copy where the caller keeps one per point.
    #[inline]
    pub fn take_top_into(&mut self, i: usize, h_m: f64, dh_m: f64, out: &mut Content) {
        if self.count() == 0 || h_m <= 0.0 || dh_m <= 0.0 {
            out[..self.count()].fill(0.0);
            return;
        }
        let floor_h = floor_depth_m(h_m);
        let upper_h = h_m - floor_h;
        let from_upper = if dh_m < upper_h { dh_m } else { upper_h };
        let from_floor = dh_m - from_upper;
        let upper_share = if upper_h > 0.0 {
            from_upper / upper_h
        } else {
            0.0
        };
        let floor_share = if from_floor > 0.0 {
            (from_floor / floor_h).min(1.0)
        } else {
            0.0
        };
        for ((o, c), fl) in out
            .iter_mut()
            .zip(&mut self.content_m)
            .zip(&mut self.floor_m)
        {
            let upper = c[i] - fl[i];
            let from_fl = fl[i] * floor_share;
            let moved = upper * upper_share + from_fl;
            fl[i] -= from_fl;
            c[i] -= moved;
            *o = moved;
        }
    }
    /// Puts `dh_m` of rice carrying `content_m` (unit × m) on top of point `i` (height `h_m`
    /// before): what reaches below [`FLOOR_LAYER_M`] joins the floor layer.
    #[inline]
    pub fn put_top(&mut self, i: usize, h_m: f64, dh_m: f64, content_m: &Content) {
        if self.count() == 0 {
            return;
        }
        let room = FLOOR_LAYER_M - h_m;
        let to_floor = if room <= 0.0 {
            0.0
        } else if dh_m <= room {
            1.0
        } else {
            room / dh_m
        };
        for ((c, fl), v) in self
            .content_m
            .iter_mut()
            .zip(&mut self.floor_m)
            .zip(content_m)
        {
            c[i] += v;
            fl[i] += v * to_floor;
        }
    }
    /// Moves the top `dh_m` of point `from` (height `from_h_m`) onto point `to` (height
    /// `to_h_m`), heights before the move.
    #[inline]
    pub fn move_top(&mut self, from: usize, from_h_m: f64, to: usize, to_h_m: f64, dh_m: f64) {
        let moved = self.take_top(from, from_h_m, dh_m);
        self.put_top(to, to_h_m, dh_m, &moved);
    }
    /// Takes the top `dh_m` of point `i` (height `h_m`) out of the heightfield, unit × m³.
    #[inline]
    pub fn take_top_m3(&mut self, i: usize, h_m: f64, dh_m: f64, cell_area_m2: f64) -> Content {
        self.take_top(i, h_m, dh_m).map(|c| c * cell_area_m2)
    }
    /// Puts `dh_m` of rice carrying `content_m3` (unit × m³) on top of point `i` (height
    /// `h_m` before).
    #[inline]
    pub fn put_top_m3(&mut self, i: usize, h_m: f64, dh_m: f64, content_m3: &Content, area: f64) {
        self.put_top(i, h_m, dh_m, &content_m3.map(|c| c / area));
    }
    /// Takes point `i`'s whole column out of the heightfield with its layers, unit × m³.
    pub fn take_column(&mut self, i: usize, cell_area_m2: f64) -> LayeredContent {
        let mut out = LayeredContent::default();
        for (f, (c, fl)) in self.content_m.iter_mut().zip(&mut self.floor_m).enumerate() {
            out.total[f] = c[i] * cell_area_m2;
            out.floor[f] = fl[i] * cell_area_m2;
            c[i] = 0.0;
            fl[i] = 0.0;
        }
        out
    }
    /// Moves the top `dh_m` of point `from` (height `from_h_m`) into point `to`'s spill carry
    /// (3.11; `to` is `from`, or the lip the rice pours over).
    #[inline]
    pub fn spill_top_into(&mut self, from: usize, from_h_m: f64, to: usize, dh_m: f64, area: f64) {
        let moved = self.take_top(from, from_h_m, dh_m);
        for (k, v) in self.carry_m3.iter_mut().zip(&moved) {
            k[to] += v * area;
        }
    }
    /// One Jacobi pass of pairwise moves (`repose_collapse::flow`): `moves` are (from, to,
    /// height m > 0), in the flow's pair order, every move computed from the heights `start_m`
    /// at the pass's start. Each point gives the top of its column, as much as all its moves
    /// take, to its receivers in proportion; what reaches a point lands on what it kept.
    pub fn apply_pass(&mut self, moves: &[(u32, u32, f64)], start_m: &[f64]) {
        if self.count() == 0 {
            return;
        }
        let n = start_m.len();
        let mut pass = core::mem::take(&mut self.pass);
        pass.tally(moves, n);
        let PassScratch {
            mut leaving,
            mut arriving,
            mut out_m,
            mut in_m,
            donors,
            receivers,
        } = pass;
        // What leaves each point (its top), and what reaches it: one `Content` per point,
        // written only where something leaves, zeroed after use where something arrives. Each
        // point's take and put touch that point alone, so their order is free.
        leaving.resize(n, [0.0; MAX_FIELDS]);
        arriving.resize(n, [0.0; MAX_FIELDS]);
        for &i in &donors {
            let i = i as usize;
            self.take_top_into(i, start_m[i], out_m[i], &mut leaving[i]);
        }
        // All MAX_FIELDS lanes, not `count`: a fixed-width loop the compiler unrolls and
        // vectorises. The lanes past `count` carry whatever `leaving` holds there (finite:
        // zeros, or a cleared store's old values) into `arriving`, where nothing reads them
        // (`put_top` takes `count` lanes) and the reset below clears them; the fields' own
        // lanes get the same operations in the same order, so the same bits.
        for &(from, to, m) in moves {
            let (from, to) = (from as usize, to as usize);
            let share = m / out_m[from];
            let (l, a) = (&leaving[from], &mut arriving[to]);
            for f in 0..MAX_FIELDS {
                a[f] += l[f] * share;
            }
        }
        for &i in &receivers {
            let i = i as usize;
            self.put_top(i, start_m[i] - out_m[i], in_m[i], &arriving[i]);
            arriving[i] = [0.0; MAX_FIELDS];
        }
        for &i in &donors {
            out_m[i as usize] = 0.0;
        }
        for &i in &receivers {
            in_m[i as usize] = 0.0;
        }
        self.pass = PassScratch {
            leaving,
            arriving,
            out_m,
            in_m,
            donors,
            receivers,
        };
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
            floor_m: vec![vec![0.0; n]; count],
            carry_m3: vec![vec![0.0; n]; count],
            kinds: Vec::new(),
            pass: PassScratch::default(),
        }
    }
    /// Takes all the content out of the heightfield (not the carry), as unit × m³.
    pub fn take_all(&mut self, cell_area_m2: f64) -> Content {
        let mut out = [0.0; MAX_FIELDS];
        for ((o, c), fl) in out
            .iter_mut()
            .zip(&mut self.content_m)
            .zip(&mut self.floor_m)
        {
            *o = cell_area_m2 * c.iter().sum::<f64>();
            c.iter_mut().for_each(|x| *x = 0.0);
            fl.iter_mut().for_each(|x| *x = 0.0);
        }
        out
    }
    /// Empties every field (the rice is gone or replaced).
    pub fn clear(&mut self) {
        for c in self
            .content_m
            .iter_mut()
            .chain(&mut self.floor_m)
            .chain(&mut self.carry_m3)
        {
            c.iter_mut().for_each(|x| *x = 0.0);
        }
    }
    /// The slide's redistribution (the deformation surface added and the volume rescaled,
    /// 2.16, 2.17): each point that lost rice gives what it lost, from its top, to one pool;
    /// each point that gained takes its gain at the pool's value on its top (at the body's
    /// mean value if nothing was lost); if nothing was gained, the pool goes back to every
    /// point in proportion to its rice (a pure rescale keeps every value). The correction also
    /// restores rice that rounding and the snap below `HEIGHT_EPSILON_M` lost, so gains and
    /// losses differ by that much, and the fields follow the volume books there: what the
    /// correction restores carries the pool's value. Monotone; conservative to the volume
    /// books' own rounding.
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
        // The body's mean value, for gains when nothing was lost (before any is taken out).
        let mut mean = [0.0; MAX_FIELDS];
        if lost == 0.0 && gained > 0.0 && total_before > 0.0 {
            for (m, c) in mean.iter_mut().zip(&self.content_m) {
                *m = c.iter().sum::<f64>() / total_before;
            }
        }
        let mut pool = [0.0; MAX_FIELDS];
        for i in 0..before_m.len() {
            let (b, a) = (before_m[i], after_m[i]);
            if a < b && b > 0.0 {
                let out = self.take_top(i, b, b - a);
                for (p, o) in pool.iter_mut().zip(&out) {
                    *p += o;
                }
            }
        }
        if gained > 0.0 {
            let value: Content = if lost > 0.0 {
                pool.map(|p| p / lost)
            } else {
                mean
            };
            for i in 0..before_m.len() {
                let (b, a) = (before_m[i], after_m[i]);
                if a > b {
                    let dh = a - b;
                    self.put_top(i, b, dh, &value.map(|v| v * dh));
                }
            }
        } else if total_after > 0.0 && pool.iter().any(|&p| p != 0.0) {
            // A pure rescale: every point keeps its layers, and takes back its share on top.
            for (i, &a) in after_m.iter().enumerate() {
                if a > 0.0 {
                    let share = a / total_after;
                    self.put_top(i, a, 0.0, &pool.map(|p| p * share));
                }
            }
        }
    }
    /// Points whose rice is gone keep no content (a few ulps of it, at most); a column no
    /// deeper than the floor layer is all floor layer.
    pub fn drop_where_empty(&mut self, height_m: &[f64]) {
        for (c, fl) in self.content_m.iter_mut().zip(&mut self.floor_m) {
            for ((x, y), &h) in c.iter_mut().zip(fl.iter_mut()).zip(height_m) {
                if h <= 0.0 {
                    *x = 0.0;
                    *y = 0.0;
                } else if h <= FLOOR_LAYER_M {
                    *y = *x;
                }
            }
        }
    }

    /// [`Fields::drop_where_empty`] at the given points only (each may come more than once).
    pub fn drop_where_empty_at(&mut self, height_m: &[f64], points: impl Iterator<Item = u32>) {
        for i in points {
            let (i, h) = (i as usize, height_m[i as usize]);
            if h > FLOOR_LAYER_M {
                continue;
            }
            for (c, fl) in self.content_m.iter_mut().zip(&mut self.floor_m) {
                if h <= 0.0 {
                    c[i] = 0.0;
                    fl[i] = 0.0;
                } else {
                    fl[i] = c[i];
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
    /// The kind each existence-probability particle is drawn as (0 rice, else the ingredient
    /// preset's index), by chance in proportion to the shares of the rice it stands for.
    pub ep_kind: Vec<u8>,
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
            ep_kind: Vec::with_capacity(n),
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
        let (h, dh) = (self.height_m[i], volume_m3 / self.lattice.cell_area_m2);
        self.fields
            .put_top_m3(i, h, dh, content, self.lattice.cell_area_m2);
        self.height_m[i] += dh;
        self.disturbed = true;
    }

    /// Lands `volume_m3` carrying `content` where rice falling at (x, z) comes to rest on a
    /// heap that has no slide of its own (the plate, the counter): the sandpile rule — a grain
    /// does not stay on a slope past repose. The parcel lands in pieces no taller than half the
    /// repose step between neighbours (`½ tan θ · spacing`: an airborne column of a tip-out is
    /// 15–20 mL, 12–17 cm on one plate point); each piece rolls from the nearest point to the
    /// steepest strictly lower neighbour for as long as its top would stand there steeper than
    /// `repose_rad` over that neighbour. A pour so builds a cone at the angle of repose
    /// (Jaeger, Nagel & Behringer 1996), not a column on one point that the rate flow drains
    /// only at the avalanche's speed (tip-out had stood 66 cm high for a moment). Heights fall
    /// strictly along a walk, so it ends.
    pub fn deposit_rolling(
        &mut self,
        x: f64,
        z: f64,
        volume_m3: f64,
        content: &Content,
        repose_rad: f64,
    ) {
        let area = self.lattice.cell_area_m2;
        let tan = libm::tan(repose_rad);
        let piece_max_m = 0.5 * tan * self.lattice.spacing_m;
        let total_dh = volume_m3 / area;
        let pieces = libm::ceil(total_dh / piece_max_m).clamp(1.0, MAX_LANDING_PIECES) as usize;
        let dh = total_dh / pieces as f64;
        let piece_content = content.map(|c| c / pieces as f64);
        let start = self.lattice.nearest(x, z);
        for _ in 0..pieces {
            let i = self.roll_down(start, dh, tan);
            self.fields
                .put_top_m3(i, self.height_m[i], dh, &piece_content, area);
            self.height_m[i] += dh;
        }
        self.disturbed = true;
    }

    /// Where `dh_m` put on point `from` comes to rest: the walk of [`Heap::deposit_rolling`].
    fn roll_down(&self, from: usize, dh_m: f64, tan_repose: f64) -> usize {
        let (px, pz, h) = (&self.lattice.x, &self.lattice.z, &self.height_m);
        let mut i = from;
        loop {
            let top = h[i] + dh_m;
            let mut next = None;
            let mut steepest = tan_repose;
            for &j in self.lattice.neighbours_of(i) {
                let j = j as usize;
                if h[j] >= h[i] {
                    continue;
                }
                let slope = (top - h[j]) / libm::hypot(px[i] - px[j], pz[i] - pz[j]);
                if slope > steepest {
                    steepest = slope;
                    next = Some(j);
                }
            }
            match next {
                Some(j) => i = j,
                None => return i,
            }
        }
    }

    /// Lands a column of `volume_m3` (its floor layer `floor_m3` of it) carrying `layers`
    /// (unit × m³) at the lattice point nearest to (x, z): its floor layer first and the rest
    /// on it, or the other way up if it was `turned_over`.
    pub fn deposit_column(
        &mut self,
        x: f64,
        z: f64,
        volume_m3: f64,
        floor_m3: f64,
        layers: &LayeredContent,
        turned_over: bool,
    ) {
        let i = self.lattice.nearest(x, z);
        let area = self.lattice.cell_area_m2;
        let floor_m3 = floor_m3.min(volume_m3);
        let mut upper = [0.0; MAX_FIELDS];
        for (u, (t, f)) in upper.iter_mut().zip(layers.total.iter().zip(&layers.floor)) {
            *u = t - f;
        }
        let parts = [
            (floor_m3 / area, &layers.floor),
            ((volume_m3 - floor_m3) / area, &upper),
        ];
        let order = if turned_over { [1, 0] } else { [0, 1] };
        let mut h = self.height_m[i];
        for k in order {
            let (dh, content) = parts[k];
            self.fields.put_top_m3(i, h, dh, content, area);
            h += dh;
        }
        self.height_m[i] += volume_m3 / area;
        self.disturbed = true;
    }

    /// Puts `dh_m` of rice carrying `content_m3` (unit × m³) on top of point `i`.
    #[inline]
    pub fn put_on_top(&mut self, i: usize, dh_m: f64, content_m3: &Content) {
        let area = self.lattice.cell_area_m2;
        self.fields
            .put_top_m3(i, self.height_m[i], dh_m, content_m3, area);
        self.height_m[i] += dh_m;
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

/// Moves height `dh_m` from the top of point `from` onto point `to` of a heightfield, with
/// the fields riding on it: the one pairwise move of every stage that moves rice point to
/// point (the pile limit, the tool's push, the old model's gathering).
#[inline]
pub fn transfer(height_m: &mut [f64], fields: &mut Fields, from: usize, to: usize, dh_m: f64) {
    if fields.count() > 0 && height_m[from] > 0.0 {
        fields.move_top(from, height_m[from], to, height_m[to], dh_m);
    }
    height_m[from] -= dh_m;
    height_m[to] += dh_m;
}
