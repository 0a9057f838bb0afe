//! The lattices' render meshes against plane geometry: a square lattice over a rectangle is
//! a full grid of points, which its triangles tile with half cells.

use chahan::{Container, Lattice, LatticeSpec};

/// A 0.30 m × 0.20 m tray with a 1 cm square lattice: every triangle is half a grid cell (a
/// right triangle with legs along x and z of one spacing, area s²/2, counter-clockwise seen
/// from above), every point is a corner of one, and together they cover the rectangle the
/// points span, `(max x − min x)(max z − min z)`.
#[test]
fn square_lattice_mesh_tiles_the_grid_with_half_cells() {
    let s = 0.01;
    let l = Lattice::new(
        &Container::rectangle(0.30, 0.20, 0.04),
        LatticeSpec::Square { spacing_m: s },
    )
    .unwrap();
    let (x, z) = (&l.x, &l.z);
    let span = |v: &[f64]| {
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - v.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let (wx, wz) = (span(x), span(z));
    let (nx, nz) = ((wx / s).round() as usize + 1, (wz / s).round() as usize + 1);
    assert_eq!(l.len(), nx * nz, "a full grid");
    let mut corner = vec![false; l.len()];
    let mut total = 0.0;
    for t in &l.triangles {
        let [a, b, c] = t.map(|v| v as usize);
        let (ux, uz) = (x[b] - x[a], z[b] - z[a]);
        let (vx, vz) = (x[c] - x[a], z[c] - z[a]);
        // Counter-clockwise seen from above (y up): (u × v)·y = uz vx − ux vz > 0.
        let area = 0.5 * (uz * vx - ux * vz);
        assert!((area - 0.5 * s * s).abs() < 1e-12, "{t:?}: area {area}");
        for (p, q) in [(a, b), (b, c), (c, a)] {
            let (dx, dz) = ((x[p] - x[q]).abs(), (z[p] - z[q]).abs());
            assert!(
                dx < s * 1.000001 && dz < s * 1.000001,
                "{t:?}: side ({dx}, {dz})"
            );
        }
        [a, b, c].iter().for_each(|&v| corner[v] = true);
        total += area;
    }
    assert!(corner.iter().all(|&c| c), "a point no triangle uses");
    assert!(
        (total - wx * wz).abs() < 1e-9,
        "{total} m² against {} m²",
        wx * wz
    );
}
