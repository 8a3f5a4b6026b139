//! Study: step and cycle convergence of the pitching driver on the NASA TM-84245 conditions.
//!
//! `cargo run --release -p stallflutter --example pitching_convergence`
use stallflutter::driver::{DriverOptions, PitchingMotion};
use stallflutter::{Case, Model};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../cases/naca0012-m03.toml"
    ))?;
    let model = Model::new(&Case::from_toml_str(&text)?)?;
    // (mach, k, mean, amplitude) of the six shipped frames.
    let frames = [
        ("7021", 0.299, 0.100, 9.00, 4.90),
        ("7110", 0.301, 0.100, 8.00, 4.90),
        ("9221", 0.302, 0.010, 9.90, 9.90),
        ("10022", 0.301, 0.098, 12.00, 9.90),
        ("10108", 0.296, 0.125, 11.90, 7.90),
        ("10208", 0.300, 0.099, 10.00, 4.90),
    ];
    println!("frame  ds(semichords)  steps  cycles  converged  diff  cl_max  cl_min  cm_min  cd_max  time_ms");
    for (name, mach, k, mean, amp) in frames {
        let motion = PitchingMotion {
            mean_deg: mean,
            amplitude_deg: amp,
            reduced_frequency: k,
            axis: 0.25,
        };
        for ds in [0.16, 0.08, 0.04, 0.02, 0.01, 0.005] {
            let opt = DriverOptions {
                step_semichords: ds,
                min_steps_per_cycle: 16,
                ..DriverOptions::default()
            };
            let t0 = std::time::Instant::now();
            let c = model.pitching(mach, &motion, &opt)?;
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            let s = &c.summary;
            println!(
                "{name:>6} {ds:>6} {:>7} {:>4} {:>5} {:.2e} {:.5} {:.5} {:.5} {:.5} {ms:.1}",
                c.steps_per_cycle,
                c.cycles,
                c.converged,
                c.cycle_difference,
                s.cl_max,
                s.cl_min,
                s.cm_min,
                s.cd_max
            );
        }
    }
    Ok(())
}
