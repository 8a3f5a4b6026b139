use stallflutter::sweep::{sweep, BranchKind, SweepOptions, speed_range};
use stallflutter::{Case, Model};
fn main() {
    let model = Model::new(&Case::dos_santos_2017()).unwrap();
    let run = |dt: f64| {
        let mut sim = model.sim_options();
        sim.dt = dt;
        let o = SweepOptions { speeds: speed_range(8.0, 20.0, 0.5), presets: vec![0.0, 5.0, 11.5, 12.5, 17.5, 19.5], branches: vec![BranchKind::Up, BranchKind::Down, BranchKind::Fresh], sim };
        sweep(&model, &o, &|| {}).unwrap()
    };
    let refp = run(1e-3);
    for dt in [8e-3, 6e-3, 5e-3, 4e-3, 2e-3] {
        let t0 = std::time::Instant::now();
        let p = run(dt);
        let ms = t0.elapsed().as_secs_f64();
        let mut flips = 0; let mut worst: f64 = 0.0; let mut worst_at = (0.0, 0.0, "");
        for (a, b) in p.iter().zip(&refp) {
            if a.response != b.response { flips += 1; println!("  flip dt {dt}: {} {} {} {:?} vs {:?} pp {:.3} vs {:.3}", a.preset_deg, a.speed_m_s, a.branch.as_str(), a.response, b.response, a.pitch_pp_deg(), b.pitch_pp_deg()); }
            else if b.pitch_pp_deg() > 1.0 { let r = ((a.pitch_pp_deg() - b.pitch_pp_deg()) / b.pitch_pp_deg()).abs(); if r > worst { worst = r; worst_at = (a.preset_deg, a.speed_m_s, a.branch.as_str()); } }
        }
        println!("dt {dt}: {flips} class flips of {}, worst pp rel diff {:.3} % at {:?}, {ms:.1} s", p.len(), 100.0 * worst, worst_at);
    }
}
