mod common;
use chahan::*;
use common::*;

fn probe(model: Model, vol: f64, deg: f64) {
    let mut sim = Simulation::new(SimConfig {
        model,
        volume_m3: vol,
        ..Default::default()
    })
    .unwrap();
    let c0 = centroid(&sim);
    let r = 0.1625;
    let hp0 = mean_height_where(&sim, |x, _| x > r - 0.03);
    println!("== {model:?} vol {vol} deg {deg}: c0 {:?} hp0 {hp0:.4}", c0);
    let mut last = 0.0;
    run_tilt(
        &mut sim,
        120.0,
        8.0,
        |t| deg * smoothstep(t / 1.0),
        |s, t| {
            if t - last >= 0.25 - 1e-9 {
                last = t;
                let st = s.stats();
                let c = centroid(s);
                println!("t {t:.2} cx {:.4} cz {:.4} speed {:.4} shift {:.2e} wall {:.3} a {:.4} tilt {:.1} hp {:.4} hm {:.4} max {:.4} close {:.1e} vol {:.4}",
              c[0], c[1], st.slide_speed_m_s, st.centroid_shift_m, st.wall_share, st.semi_major_m, st.tilt_rad.to_degrees(),
              mean_height_where(s, |x, _| x > r - 0.03), mean_height_where(s, |x, _| x < -r + 0.03), max_height(s), s.volumes().closure_rel_error(), s.volumes().pan_m3 / s.volumes().initial_m3);
            }
        },
    );
}

#[test]
fn scratch() {
    let args: Vec<String> = std::env::var("P")
        .unwrap_or("thesis 0.0008 30".into())
        .split(' ')
        .map(String::from)
        .collect();
    probe(
        Model::parse(&args[0]).unwrap(),
        args[1].parse().unwrap(),
        args[2].parse().unwrap(),
    );
}
