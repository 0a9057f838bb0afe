//! The floor polygon's edge geometry (2.2) against plane geometry: edge lengths and midpoints
//! of the rectangular presets, the perimeter of a regular polygon (2 n r tan(π/n)), and the
//! closest point of an edge segment against a brute-force search along the segment. The
//! closest point is where spilled rice crosses the rim (free_fall.rs).

use chahan::internals::container::{Container, Edge};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn baking_dish_edges_have_the_rectangles_lengths_and_midpoints() {
    let dish = Container::baking_dish(); // 0.33 m (x) × 0.23 m (z)
    let mut lengths: Vec<f64> = dish.edges().iter().map(Edge::length_m).collect();
    lengths.sort_by(f64::total_cmp);
    for (got, want) in lengths.iter().zip([0.23, 0.23, 0.33, 0.33]) {
        assert!(close(*got, want, 1e-12), "edge length {got}, want {want}");
    }
    assert!(close(dish.perimeter_m(), 1.12, 1e-12));
    let mut mids: Vec<[f64; 2]> = dish.edges().iter().map(Edge::midpoint).collect();
    mids.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let want = [[-0.165, 0.0], [0.0, -0.115], [0.0, 0.115], [0.165, 0.0]];
    for (m, w) in mids.iter().zip(want) {
        assert!(
            close(m[0], w[0], 1e-12) && close(m[1], w[1], 1e-12),
            "midpoint {m:?}, want {w:?}"
        );
    }
}

#[test]
fn round_pan_perimeter_is_that_of_a_regular_64_gon_around_its_inscribed_circle() {
    let pan = Container::round_pan();
    let r = 0.325 / 2.0;
    let n = 64.0;
    let want = 2.0 * n * r * (std::f64::consts::PI / n).tan();
    assert!(
        close(pan.perimeter_m(), want, 1e-12),
        "{}",
        pan.perimeter_m()
    );
    // Every edge's midpoint touches the inscribed circle.
    for e in pan.edges() {
        let [x, z] = e.midpoint();
        assert!(
            close(x.hypot(z), r, 1e-12),
            "midpoint at r = {}",
            x.hypot(z)
        );
    }
}

/// The closest point of the segment by sampling it finely (an independent reference).
fn brute_force_closest(e: &Edge, x: f64, z: f64) -> f64 {
    const SAMPLES: usize = 20_000;
    (0..=SAMPLES)
        .map(|k| {
            let t = k as f64 / SAMPLES as f64;
            let px = e.start[0] + t * (e.end[0] - e.start[0]);
            let pz = e.start[1] + t * (e.end[1] - e.start[1]);
            (px - x).hypot(pz - z)
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn closest_point_of_an_edge_is_the_nearest_point_of_its_segment() {
    // A triangle with a slanted edge, so both coordinates of the projection matter.
    let tri = Container::new(&[[0.0, 0.0], [0.3, 0.05], [0.1, 0.25]], 0.05).expect("convex");
    let queries = [
        [0.5, 0.5],
        [-0.2, 0.1],
        [0.15, 0.1],
        [0.4, -0.3],
        [0.0, 0.6],
        [1.0, 0.05],
    ];
    for e in tri.edges() {
        for [x, z] in queries {
            let c = e.closest_point(x, z);
            // On the segment: collinear with its ends and between them.
            let (dx, dz) = (e.end[0] - e.start[0], e.end[1] - e.start[1]);
            let cross = (c[0] - e.start[0]) * dz - (c[1] - e.start[1]) * dx;
            assert!(cross.abs() < 1e-12, "{c:?} is off the edge {e:?}");
            let len = e.length_m();
            let along = ((c[0] - e.start[0]) * dx + (c[1] - e.start[1]) * dz) / len;
            assert!(
                (-1e-12..=len + 1e-12).contains(&along),
                "{c:?} beyond the ends of {e:?}"
            );
            let d = (c[0] - x).hypot(c[1] - z);
            let best = brute_force_closest(e, x, z);
            assert!(
                d <= best + 1e-9 && d >= best - 2e-5,
                "closest point {c:?} of {e:?} to ({x}, {z}) is {d} m away; the nearest sample {best}"
            );
        }
    }
}

#[test]
fn presets_by_name_are_the_documented_containers() {
    let pan = Container::preset("round-pan").expect("round-pan");
    assert_eq!(pan, Container::round_pan());
    assert!(close(pan.inradius_m(), 0.325 / 2.0, 1e-12));
    assert_eq!(pan.edges().len(), 64);
    assert!(close(pan.wall_height_m(), 0.064, 0.0));
    let tray = Container::preset("square-tray").expect("square-tray");
    assert!(close(tray.area_m2(), 0.30 * 0.30, 1e-15));
    assert!(close(tray.wall_height_m(), 0.04, 0.0));
    let dish = Container::preset("baking-dish").expect("baking-dish");
    assert!(close(dish.area_m2(), 0.33 * 0.23, 1e-15));
    assert!(close(dish.wall_height_m(), 0.06, 0.0));
    for name in ["wok", "", "Round-Pan"] {
        assert!(Container::preset(name).is_none(), "{name:?} accepted");
    }
}

/// `Container::contains` answers most points from two discs before the edge-by-edge test:
/// every answer must be the edge test's (`inside_distance ≥ 0`, the definition), on a grid
/// through the pan, the tray, the dish and the plate, and on rings hugging the inscribed and
/// circumscribed circles, where the discs hand over to the edges.
#[test]
fn quick_floor_test_agrees_with_the_edge_by_edge_test_everywhere() {
    // One floor away from the origin: the cached discs are about the floor's own centre.
    let shifted: Vec<[f64; 2]> = Container::round_pan()
        .vertices()
        .iter()
        .map(|v| [v[0] + 0.31, v[1] - 0.17])
        .collect();
    for c in [
        Container::round_pan(),
        Container::square_tray(),
        Container::baking_dish(),
        Container::plate(),
        Container::new(&shifted, 0.05).expect("a convex polygon"),
    ] {
        let exact = |x: f64, z: f64| c.inside_distance(x, z) >= 0.0;
        let [cx, cz] = c.centre();
        let outer = c
            .vertices()
            .iter()
            .map(|v| libm::hypot(v[0] - cx, v[1] - cz))
            .fold(0.0, f64::max);
        let inner = c.inradius_m();
        let mut checked = (0, 0);
        let n = 301;
        for a in 0..n {
            for b in 0..n {
                let x = cx + outer * 1.2 * (2.0 * a as f64 / (n - 1) as f64 - 1.0);
                let z = cz + outer * 1.2 * (2.0 * b as f64 / (n - 1) as f64 - 1.0);
                assert_eq!(c.contains(x, z), exact(x, z), "({x}, {z})");
                checked.0 += exact(x, z) as usize;
                checked.1 += 1;
            }
        }
        for r in [1.0 - 1e-12, 1.0, 1.0 + 1e-12]
            .into_iter()
            .flat_map(|f| [inner * f, outer * f])
        {
            for k in 0..720 {
                let t = k as f64 * std::f64::consts::TAU / 720.0;
                let (x, z) = (cx + r * t.cos(), cz + r * t.sin());
                assert_eq!(c.contains(x, z), exact(x, z), "r {r}, ({x}, {z})");
            }
        }
        assert!(
            checked.0 > 0 && checked.0 < checked.1,
            "the grid straddles the floor"
        );
    }
}
