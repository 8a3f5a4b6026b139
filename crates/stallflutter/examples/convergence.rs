//! Step-size convergence and scheme comparison (docs/model.md, "Time integration").
//!
//! `cargo run --release -p stallflutter --example convergence`
use stallflutter::integrate::Scheme;
use stallflutter::{Case, Model};
use std::time::Instant;

fn main() -> Result<(), stallflutter::Error> {
    let model = Model::new(&Case::dos_santos_2017())?;
    println!("| U (m/s) | preset (deg) | dt (s) | response | pitch pp (deg) | change vs 2 dt | plunge pp (mm) | f (Hz) | wall (ms) |");
    println!("|---|---|---|---|---|---|---|---|---|");
    for &(u, p) in &[(15.5, 0.0), (17.0, 0.0), (15.5, 11.5), (12.0, 17.5)] {
        let mut prev: Option<f64> = None;
        for dt in [4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4] {
            let mut o = model.sim_options();
            o.dt = dt;
            let t0 = Instant::now();
            let s = model.simulate(u, p, &o)?;
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            let m = &s.summary;
            let change = prev
                .map(|q| format!("{:+.3} %", 100.0 * (m.pitch_pp_deg - q) / q))
                .unwrap_or_else(|| "–".into());
            println!(
                "| {u} | {p} | {dt:.1e} | {} | {:.4} | {change} | {:.3} | {:.4} | {ms:.1} |",
                m.response.as_str(),
                m.pitch_pp_deg,
                m.plunge_pp_mm,
                m.frequency_hz.unwrap_or(f64::NAN)
            );
            prev = Some(m.pitch_pp_deg);
        }
    }
    println!();
    println!("| scheme | dt (s) | response | pitch pp (deg) at 15.5 m/s | wall (ms) |");
    println!("|---|---|---|---|---|");
    for (scheme, dt) in [
        (Scheme::Etdrk4, 1e-3),
        (Scheme::Rk4, 1e-3),
        (Scheme::Rk4, 2e-4),
        (Scheme::Rk4, 1e-4),
        (Scheme::Rk4, 5e-5),
    ] {
        let mut o = model.sim_options();
        o.dt = dt;
        o.scheme = scheme;
        let t0 = Instant::now();
        let s = model.simulate(15.5, 0.0, &o)?;
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        println!(
            "| {scheme:?} | {dt:.0e} | {} | {:.4} | {ms:.1} |",
            s.summary.response.as_str(),
            s.summary.pitch_pp_deg
        );
    }
    Ok(())
}
