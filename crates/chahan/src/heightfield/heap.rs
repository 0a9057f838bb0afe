//! The rice on one body (pan, plate or counter): its heightfield and what is drawn of it.

use crate::heightfield::container::Container;
use crate::heightfield::lattice::Lattice;

/// Heights below this are snapped to zero, m: keeps f64 heights far from subnormals (which
/// are slow in WebAssembly) while losing at most floor area × 1e-12 m³ until the next volume
/// correction restores it.
pub const HEIGHT_EPSILON_M: f64 = 1e-12;

/// Drawn state of a lattice point's existence-probability particle (3.3.3).
pub const UNDECIDED: u8 = 2;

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

    /// Adds `volume_m3` of rice at the lattice point nearest to (x, z).
    pub fn deposit(&mut self, x: f64, z: f64, volume_m3: f64) {
        let i = self.lattice.nearest(x, z);
        self.height_m[i] += volume_m3 / self.lattice.cell_area_m2;
        self.disturbed = true;
    }

    /// Number of existence-probability particles drawn this step.
    pub fn ep_count(&self) -> usize {
        self.ep_particles.len() / 4
    }
}
