//! `displace` against symmetry and the volume books.

use super::*;
use crate::base::math::Quat;
use crate::heightfield::lattice::{Lattice, LatticeSpec};

/// A ladle pressed straight down (not moving, not carrying) into a 5 mm layer, its bowl's
/// centre 5 cm to the +z side of the pan's centre on a square lattice: the rice in its way
/// goes outwards from the footprint's centre, so what it pushes is spread evenly about the
/// tool's plane of symmetry (z = 5 cm; its handle runs along −x): the rice gained has its
/// centroid on that plane (to a quarter spacing: the push runs point after point), not off
/// to one side, and none is lost. (Along x the handle's heel is in the footprint, so its
/// centre lies a little towards −x.)
#[test]
fn a_tool_that_does_not_move_pushes_the_rice_outwards_from_under_its_centre() {
    let c = Container::round_pan();
    let l = Lattice::new(&c, LatticeSpec::Square { spacing_m: 0.005 }).unwrap();
    let mut body = Heap::new(c, l);
    body.height_m.iter_mut().for_each(|f| *f = 0.005);
    let before = body.height_m.clone();
    let centre = body.lattice.nearest(0.0, 0.05);
    let (xc, zc) = (body.lattice.x[centre], body.lattice.z[centre]);
    assert!(xc.abs() < 1e-12 && (zc - 0.05).abs() < 1e-12);
    let p = ToolParams::default();
    let shape = ToolShape::new(ToolKind::Ladle, &p);
    let pan = PanPose::new(Vec3::new(0.0, 0.15, 0.0), Quat::IDENTITY);
    // The bowl's outside bottom 2 mm above the floor.
    let tool = PanPose::new(
        Vec3::new(xc, 0.15 + p.bowl_shell_m + 0.002, zc),
        Quat::IDENTITY,
    );
    let tc = Container::regular_polygon(p.bowl_radius_m, 32, p.bowl_depth_m);
    let tl = Lattice::new(&tc, LatticeSpec::Ring { rings: 5 }).unwrap();
    let mut tool_heap = Heap::new(tc, tl);
    let d = Displacement {
        shape: &shape,
        tool_now: &tool,
        tool_before: &tool,
        body_now: &pan,
        body_before: &pan,
        carry_ok: false,
        repose_angle_rad: 35f64.to_radians(),
    };
    let t = displace(&d, &mut body, &mut tool_heap, None);
    assert!(t.pushed_m3 > 0.0 && t.scooped_m3 == 0.0, "{t:?}");
    let area = body.lattice.cell_area_m2;
    let (mut gained, mut gz, mut gx) = (0.0, 0.0, 0.0);
    for i in 0..body.lattice.len() {
        let d = body.height_m[i] - before[i];
        if d > 0.0 {
            gained += d * area;
            gx += d * area * body.lattice.x[i];
            gz += d * area * body.lattice.z[i];
        }
    }
    let (gx, gz) = (gx / gained, gz / gained);
    let q = 0.25 * body.lattice.spacing_m;
    assert!(
        (gz - zc).abs() < q,
        "the pushed rice's centroid ({gx}, {gz}) is off the bowl's plane z = {zc}"
    );
    // Outwards every way (the bowl is round): the pushed rice lies about as far from the
    // bowl's centre along z as along x (within a fifth; 15.9 and 17.3 mm here, on a square
    // lattice). Pushed along x alone it lies more than twice as far along x.
    let (mut sxx, mut szz) = (0.0, 0.0);
    for i in 0..body.lattice.len() {
        let d = body.height_m[i] - before[i];
        if d > 0.0 {
            sxx += d * (body.lattice.x[i] - xc).powi(2);
            szz += d * (body.lattice.z[i] - zc).powi(2);
        }
    }
    assert!(
        ((szz / sxx).sqrt() - 1.0).abs() < 0.2,
        "pushed rice spread {:.1} mm along x, {:.1} mm along z",
        1e3 * (sxx / gained * area).sqrt(),
        1e3 * (szz / gained * area).sqrt()
    );
    let v: f64 = body.height_m.iter().sum::<f64>() - before.iter().sum::<f64>();
    assert!(v.abs() * area < 1e-15, "volume changed by {} m³", v * area);
}

/// A level spatula blade 1 mm above the floor moved 5 mm along +x in one step, its front
/// edge into a 1 cm layer (rice from x = −7.5 mm on; the blade's front edge reaches −5 mm),
/// not carrying: the rice in its way is pushed ahead and piled as a wedge that
/// falls away from the blade at no more than the angle of repose (module docs, step 4:
/// Sumner et al.'s displacement; each point ahead rises to at most the next one + tan θ ·
/// their distance), not heaped on the first free point; none is lost. Checked along the
/// push (pairs along x where rice was piled, neither of them under the blade).
#[test]
fn rice_pushed_by_a_moving_blade_is_piled_ahead_no_steeper_than_the_angle_of_repose() {
    let c = Container::round_pan();
    let l = Lattice::new(&c, LatticeSpec::Square { spacing_m: 0.005 }).unwrap();
    let mut body = Heap::new(c, l);
    let p = ToolParams::default();
    for i in 0..body.lattice.len() {
        body.height_m[i] = if body.lattice.x[i] > -0.0075 {
            0.01
        } else {
            0.0
        };
    }
    let before = body.height_m.clone();
    let shape = ToolShape::new(ToolKind::Spatula, &p);
    let front = |x: f64| x + 0.5 * p.blade_length_m;
    let pan = PanPose::new(Vec3::new(0.0, 0.15, 0.0), Quat::IDENTITY);
    let y = 0.15 + p.blade_thickness_m + 0.001;
    let (x_was, x_now) = (
        -0.01 - 0.5 * p.blade_length_m,
        -0.005 - 0.5 * p.blade_length_m,
    );
    assert!((front(x_now) + 0.005).abs() < 1e-12);
    let was = PanPose::new(Vec3::new(x_was, y, 0.0), Quat::IDENTITY);
    let now = PanPose::new(Vec3::new(x_now, y, 0.0), Quat::IDENTITY);
    let tc = Container::rectangle(p.blade_length_m, p.blade_width_m, 0.01);
    let tl = Lattice::new(&tc, LatticeSpec::Square { spacing_m: 0.01 }).unwrap();
    let mut tool_heap = Heap::new(tc, tl);
    let theta = 35f64.to_radians();
    let d = Displacement {
        shape: &shape,
        tool_now: &now,
        tool_before: &was,
        body_now: &pan,
        body_before: &pan,
        carry_ok: false,
        repose_angle_rad: theta,
    };
    let t = displace(&d, &mut body, &mut tool_heap, None);
    assert!(t.pushed_m3 > 0.0 && t.scooped_m3 == 0.0, "{t:?}");
    let mut steepest: f64 = 0.0;
    for (k, &[i, j]) in body.lattice.pairs.iter().enumerate() {
        let [dx, dz] = body.lattice.pair_offset[k];
        let (i, j) = (i as usize, j as usize);
        let (hi, hj) = (body.height_m[i], body.height_m[j]);
        let gained = hi > before[i] || hj > before[j];
        if dz.abs() < 1e-12 && gained && hi >= before[i] && hj >= before[j] {
            steepest = steepest.max((body.height_m[i] - body.height_m[j]).abs() / dx.abs());
        }
    }
    assert!(
        steepest <= libm::tan(theta) * (1.0 + 1e-9),
        "the pushed rice stands at {:.1}° ahead of the blade",
        libm::atan(steepest).to_degrees()
    );
    let v: f64 = body.height_m.iter().sum::<f64>() - before.iter().sum::<f64>();
    assert!(v.abs() * body.lattice.cell_area_m2 < 1e-15);
}
