use chahan::*;
fn tilt_pose(deg: f64) -> PanPose {
    PanPose::new(
        Vec3::new(0.0, 0.15, 0.0),
        Quat::from_axis_angle(Vec3::new(0.0, 0.0, 1.0), -deg.to_radians()),
    )
}
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map(|s| s.as_str()).unwrap_or("sweep");
    let rings: u32 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10);
    let hz: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(120.0);
    let cfg = SimConfig {
        lattice: LatticeSpec::Ring { rings },
        ..Default::default()
    };
    let mut sim = Simulation::new(cfg).unwrap();
    let dt = 1.0 / hz;
    match mode {
        "sweep" => {
            let mut t = 0.0;
            let mut deg = 0.0;
            while deg <= 75.0 {
                // tilt at 5°/s, hold 3 s at each 5°
                let target = deg;
                let start = (deg - 5.0f64).max(0.0);
                for k in 0..(4.0 * hz) as usize {
                    t += dt;
                    let tt = k as f64 * dt;
                    let a = if tt < 1.0 {
                        start + (target - start) * tt
                    } else {
                        target
                    };
                    sim.step(dt, tilt_pose(a)).unwrap();
                }
                let v = sim.volumes();
                let cap = chahan::spill_boundary::capacity_m3(
                    &sim.config().container,
                    35f64.to_radians(),
                    target.to_radians(),
                    0.002,
                );
                println!("{deg:5.1}° pan {:.4} cap {:.4} air {:.5} plate {:.5} counter {:.5} close {:.1e} maxh {:.4} wall {:.2}", v.pan_m3 / v.initial_m3, (cap / v.initial_m3).min(1.0), v.air_m3/v.initial_m3, v.plate_m3/v.initial_m3, v.counter_m3/v.initial_m3, v.closure_rel_error(), sim.pan().height_m.iter().cloned().fold(0.0, f64::max), sim.stats().wall_share);
                if std::env::var("PROF").is_ok() {
                    let l = &sim.pan().lattice;
                    let mut row: Vec<(f64, f64, f64)> = (0..l.len())
                        .filter(|&i| l.z[i].abs() < 1e-9)
                        .map(|i| (l.x[i], sim.pan().height_m[i], sim.pan().spill_boundary_m[i]))
                        .collect();
                    row.sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap());
                    println!(
                        "   {}",
                        row.iter()
                            .map(|(x, h, k)| format!(
                                "{:.0}:{:.1}/{:.0}",
                                x * 100.0,
                                h * 1000.0,
                                k.max(-99.0) * 1000.0
                            ))
                            .collect::<Vec<_>>()
                            .join(" ")
                    );
                    let imax = (0..l.len())
                        .max_by(|&a, &b| {
                            sim.pan().height_m[a]
                                .partial_cmp(&sim.pan().height_m[b])
                                .unwrap()
                        })
                        .unwrap();
                    println!("   max at x {:.3} z {:.3}", l.x[imax], l.z[imax]);
                }
                deg += 5.0;
                let _ = t;
            }
        }
        _ => {
            // slide: +25 then -25
            let mut sim = Simulation::new(SimConfig {
                volume_m3: 0.0004,
                ..SimConfig::default()
            })
            .unwrap();
            for i in 0..(7.0 * hz) as usize {
                let t = i as f64 * dt;
                let ss = |u: f64| {
                    let u = u.clamp(0.0, 1.0);
                    u * u * (3.0 - 2.0 * u)
                };
                let deg = if t < 1.0 {
                    25.0 * ss(t)
                } else if t < 3.0 {
                    25.0
                } else if t < 5.0 {
                    25.0 - 50.0 * ss((t - 3.0) / 2.0)
                } else {
                    -25.0
                };
                sim.step(dt, tilt_pose(deg)).unwrap();
                if i % (hz as usize / 8) == 0 {
                    let g = chahan::deformation_surface::moments(
                        &sim.pan().lattice,
                        &sim.pan().height_m,
                    );
                    println!(
                        "t {:.2} G {:.4} speed {:.3} wall {:.2} maxh {:.4} pan {:.4}",
                        i as f64 * dt,
                        g.centroid_m[0],
                        sim.stats().slide_speed_m_s,
                        sim.stats().wall_share,
                        sim.pan().height_m.iter().cloned().fold(0.0, f64::max),
                        sim.volumes().pan_m3 / sim.volumes().initial_m3
                    );
                }
            }
        }
    }
}
