use stallflutter::{Case, Model};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let dt: f64 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(4e-3);
    let reps: usize = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(30);
    let model = Model::new(&Case::dos_santos_2017()).unwrap();
    let mut o = model.sim_options();
    o.dt = dt;
    o.store_series = false;
    let mut ts = vec![];
    let mut last = None;
    for _ in 0..reps {
        let t0 = std::time::Instant::now();
        let s = model.simulate(15.5, 0.0, &o).unwrap();
        ts.push(t0.elapsed().as_secs_f64() * 1e3);
        last = Some(s);
    }
    ts.sort_by(f64::total_cmp);
    let s = last.unwrap();
    println!(
        "dt {dt} median {:.3} ms min {:.3} pp {:.5} {:?}",
        ts[ts.len() / 2],
        ts[0],
        s.summary.pitch_pp_deg,
        s.work
    );
}
