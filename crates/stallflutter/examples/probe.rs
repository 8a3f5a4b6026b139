use stallflutter::integrate::Scheme;
use stallflutter::{Case, Model};
fn main() -> Result<(), stallflutter::Error> {
    let model = Model::new(&Case::dos_santos_2017())?;
    let r = model.flutter(0.0)?;
    println!("{:?}", r.outcome);
    for &(u, p) in &[
        (13.0, 0.0),
        (14.0, 0.0),
        (15.5, 0.0),
        (17.0, 0.0),
        (15.5, 11.5),
        (12.0, 12.5),
        (12.0, 17.5),
    ] {
        for dt in [4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4] {
            let mut o = model.sim_options();
            o.dt = dt;
            o.duration = 20.0;
            let t0 = std::time::Instant::now();
            let s = model.simulate(u, p, &o)?;
            let el = t0.elapsed();
            let m = &s.summary;
            println!("U={u} p={p} dt={dt:e}: {:?} pp={:.5} plunge={:.4} mean={:.4} f={:?} sigma={:?} ({:.1} ms)", m.response, m.pitch_pp_deg, m.plunge_pp_mm, m.pitch_mean_deg, m.frequency_hz, m.growth_rate_per_s, el.as_secs_f64()*1e3);
        }
    }
    let mut o = model.sim_options();
    o.scheme = Scheme::Rk4;
    o.dt = 5e-5;
    let s = model.simulate(15.5, 0.0, &o)?;
    println!(
        "RK4 5e-5: {:?} pp={:.5}",
        s.summary.response, s.summary.pitch_pp_deg
    );
    Ok(())
}
