mod common;
use chahan::*;
use common::*;

#[test]
fn scratch() {
    let mut s = Simulation::new(SimConfig::default()).unwrap();
    let keys = [(0.0, 0.0), (1.0, 25.0), (3.0, 25.0), (5.0, -25.0), (7.0, -25.0), (8.0, 0.0)];
    let mut last = 0.0;
    run_tilt(&mut s, 120.0, 8.0, |t| eased_keys(t, &keys), |s, t| {
        if t - last >= 0.125 - 1e-9 {
            last = t;
            let st = s.stats();
            let c = centroid(s);
            println!("t {t:.3} tilt {:.1} cx {:.4} speed {:.4} shift {:.2e} wall {:.3} a {:.4} b {:.2e} beta {:.1} max {:.4}",
              eased_keys(t, &keys), c[0], st.slide_speed_m_s, st.centroid_shift_m, st.wall_share, st.semi_major_m, st.surface_height_m, st.tilt_rad.to_degrees(), max_height(s));
        }
    });
}
