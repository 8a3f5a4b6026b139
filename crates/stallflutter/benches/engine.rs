//! Benchmarks of the hot paths: one converged 20 s simulation of the paper section at 15.5 m/s
//! (target <= 20 ms), one flutter-speed search at zero preset (target <= 5 ms), and the
//! right-hand side and Jacobian they are built from, and a small parallel bifurcation sweep.
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use stallflutter::aero::Branch;
use stallflutter::stability::{equilibrium, jacobian};
use stallflutter::sweep::{sweep, BranchKind, SweepOptions};
use stallflutter::system::MAX_STATES;
use stallflutter::{AeroKind, Case, Model};

fn benches(c: &mut Criterion) {
    // The paper's section with the generic readings (a stalling LCO at 15.5 m/s), the workload
    // of the documented figures; the paper case's readings changed after the readings study.
    let case = Case::from_toml_str(include_str!(
        "../../../cases/dos-santos-2017-semichord.toml"
    ))
    .expect("shipped case");
    let model = Model::new(&case).expect("shipped case");
    let opt = model.sim_options();
    c.bench_function("simulate_20s_15.5ms_bl", |b| {
        b.iter(|| {
            model
                .simulate(black_box(15.5), 0.0, &opt)
                .expect("simulate")
        })
    });
    let attached = model.clone().with_aero(AeroKind::BlAttached);
    c.bench_function("simulate_20s_15.5ms_bl_attached", |b| {
        b.iter(|| {
            attached
                .simulate(black_box(15.5), 0.0, &opt)
                .expect("simulate")
        })
    });
    c.bench_function("flutter_search_preset0_bl", |b| {
        b.iter(|| model.flutter(black_box(0.0)).expect("flutter"))
    });
    c.bench_function("flutter_search_preset5_bl", |b| {
        b.iter(|| model.flutter(black_box(5.0)).expect("flutter"))
    });
    // A small bifurcation sweep: 5 airspeeds x 1 preset x 3 branches = 15 runs of 20 s, in
    // parallel on the machine's cores.
    let sw = SweepOptions {
        speeds: vec![12.0, 13.0, 14.0, 15.0, 16.0],
        presets: vec![11.5],
        branches: vec![BranchKind::Up, BranchKind::Down, BranchKind::Fresh],
        sim: model.sim_options(),
    };
    let mut group = c.benchmark_group("sweep");
    group.sample_size(10);
    group.bench_function("sweep_15_runs_11.5deg", |b| {
        b.iter(|| sweep(&model, black_box(&sw), &|| {}).expect("sweep"))
    });
    group.finish();
    let sys = model.system(15.5, 0.0).expect("system");
    let (y, mode) = sys.initial_state(0.0, 0.02, 0.0, 0.0);
    c.bench_function("rhs_bl", |b| {
        let mut dy = [0.0; MAX_STATES];
        b.iter(|| sys.rhs(black_box(&y), &mode, Branch::AsWritten, &mut dy))
    });
    let eq = equilibrium(&sys, None).expect("equilibrium");
    c.bench_function("jacobian_bl", |b| {
        b.iter(|| jacobian(&sys, black_box(&eq.state), &eq.mode, Branch::First))
    });
}

criterion_group!(engine, benches);
criterion_main!(engine);
