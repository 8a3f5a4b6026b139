//! Internal accuracy checks of the continuation (flow map, monodromy, brute force).

use super::shooting::multipliers;
use super::*;
use crate::Case;

fn paper() -> Model {
    Model::new(&Case::dos_santos_2017()).unwrap()
}

#[test]
fn probe_fd_accuracy() {
    let model = paper();
    let opt = model.continuation_options(12.0, 20.0);
    for u in [14.2, 15.5] {
        let (mut sh, p) = settled_orbit(&model, &opt, u);
        let n = sh.n;
        let z = p.solved.z.clone();
        let mode = p.solved.mode;
        let (r0, _) = sh.residual(&z, &mode).unwrap();
        println!("U {u}: residual {:.2e} events {}", r0.amax(), p.solved.end.events);
        for (central, step) in [(false, 1e-8), (false, 1e-7), (false, 1e-6), (false, 1e-5), (true, 1e-6), (true, 1e-5), (true, 1e-4), (true, 1e-3)] {
            sh.central = central;
            sh.fd_step = step;
            let j = sh.jacobian(&z, &mode, &r0).unwrap();
            let (m, t) = multipliers(&j, n);
            let tr = (m[t] - nalgebra::Complex::new(1.0, 0.0)).norm();
            let mx = m.iter().enumerate().filter(|(i, _)| *i != t).map(|(_, v)| v.norm()).fold(0.0, f64::max);
            println!("  central {central} step {step:.0e}: trivial error {tr:.2e}, max modulus {mx:.6}, top {:?}", &m[..4]);
        }
    }
}

#[test]
fn probe_smoothness() {
    let model = paper();
    let opt = model.continuation_options(12.0, 20.0);
    let mut run_opt = opt.clone();
    run_opt.tolerance = 1e-3;
    let (sh, p) = settled_orbit(&model, &run_opt, 13.6);
    let z = p.solved.z.clone();
    let mode = p.solved.mode;
    let (r0, _) = sh.residual(&z, &mode).unwrap();
    for k in [1usize, 3, 12, 13, 16] {
        let mut line = format!("dir {k}:");
        for t in [-1e-3, -1e-4, -1e-5, -1e-6, 1e-6, 1e-5, 1e-4, 1e-3] {
            let mut zz = z.clone();
            zz[k] += t;
            let (r, _) = sh.residual(&zz, &mode).unwrap();
            line += &format!(" {:+.4e}", (r[12] - r0[12]) / t);
        }
        println!("{line}");
    }
}

#[test]
fn probe_newton_line() {
    let model = paper();
    let opt = model.continuation_options(12.0, 20.0);
    let mut run_opt = opt.clone();
    run_opt.tolerance = 1e-3;
    let (sh, p) = settled_orbit(&model, &run_opt, 13.6);
    let n = sh.n;
    let mut z = p.solved.z.clone();
    let mut mode = p.solved.mode;
    for it in 0..6 {
        let (r0, end) = sh.residual(&z, &mode).unwrap();
        let j = sh.jacobian(&z, &mode, &r0).unwrap();
        let mut m = nalgebra::DMatrix::zeros(n + 2, n + 2);
        m.view_mut((0, 0), (n + 1, n + 2)).copy_from(&j);
        m[(n + 1, n + 1)] = 1.0;
        let mut rhs = nalgebra::DVector::zeros(n + 2);
        for i in 0..=n {
            rhs[i] = -r0[i];
        }
        let sv = m.clone().svd(false, false).singular_values;
        let dz = m.lu().solve(&rhs).unwrap();
        let mut line = format!("it {it} |r| {:.3e} smin {:.2e} smax {:.2e} dz {:.2e}:", r0.amax(), sv.min(), sv.max(), dz.amax());
        for lam in [0.25, 0.5, 1.0] {
            let (r, _) = sh.residual(&(&z + &dz * lam), &mode).unwrap();
            line += &format!(" {lam}: {:.3e} (i{})", r.amax(), r.iamax());
        }
        println!("{line}");
        println!("   r0 = {:?}", r0.iter().map(|v| format!("{v:.1e}")).collect::<Vec<_>>());
        z += dz;
        mode = end.mode;
    }
}

#[test]
fn probe_line_scan() {
    let model = paper();
    let opt = model.continuation_options(12.0, 20.0);
    let mut run_opt = opt.clone();
    run_opt.tolerance = 1e-3;
    let (sh, p) = settled_orbit(&model, &run_opt, 13.6);
    let n = sh.n;
    let z = p.solved.z.clone();
    let mode = p.solved.mode;
    let (r0, _) = sh.residual(&z, &mode).unwrap();
    let j = sh.jacobian(&z, &mode, &r0).unwrap();
    let mut m = nalgebra::DMatrix::zeros(n + 2, n + 2);
    m.view_mut((0, 0), (n + 1, n + 2)).copy_from(&j);
    m[(n + 1, n + 1)] = 1.0;
    let mut rhs = nalgebra::DVector::zeros(n + 2);
    for i in 0..=n {
        rhs[i] = -r0[i];
    }
    let dz = m.lu().solve(&rhs).unwrap();
    println!("dz = {:?}", dz.iter().map(|v| format!("{v:.1e}")).collect::<Vec<_>>());
    for k in 0..=20 {
        let lam = k as f64 / 20.0;
        let (r, e) = sh.residual(&(&z + &dz * lam), &mode).unwrap();
        let lin = &r0 + &j * &dz * lam;
        println!("lam {lam:.2} r12 {:+.5e} lin {:+.5e} r1 {:+.4e} r16 {:+.4e} ev {}", r[12], lin[12], r[1], r[16], e.events);
    }
}

#[test]
fn probe_dt() {
    let model = paper();
    for dt in [2e-3, 1e-3, 5e-4, 2.5e-4] {
        let mut opt = model.continuation_options(12.0, 20.0);
        opt.dt_s = dt;
        let (_sh, p) = settled_orbit(&model, &opt, 15.5);
        println!("mode {:?}", p.solved.mode);
        println!("dt {dt:.1e}: trivial error {:.3e} max modulus {:.6} amplitude {:.5} deg events {}", p.trivial_error(), p.max_modulus(), p.pitch_amplitude().to_degrees(), p.solved.end.events);
    }
}

#[test]
fn probe_dalpha() {
    for da in [2.1, 0.0] {
        let mut case = Case::dos_santos_2017();
        case.aero.beddoes_leishman.d_alpha1_deg = da;
        let model = Model::new(&case).unwrap();
        for dt in [1e-3, 2.5e-4] {
            let mut opt = model.continuation_options(12.0, 20.0);
            opt.dt_s = dt;
            let (_sh, p) = settled_orbit(&model, &opt, 15.5);
            println!("dalpha {da} dt {dt:.1e}: trivial error {:.3e} max modulus {:.6} amplitude {:.5} deg events {}", p.trivial_error(), p.max_modulus(), p.pitch_amplitude().to_degrees(), p.solved.end.events);
        }
    }
}

#[test]
fn probe_shift() {
    let mut case = Case::dos_santos_2017();
    case.aero.beddoes_leishman.d_alpha1_deg = 0.0;
    let model = Model::new(&case).unwrap();
    for dt in [1e-3, 2.5e-4] {
        let mut opt = model.continuation_options(12.0, 20.0);
        opt.dt_s = dt;
        let (sh, p) = settled_orbit(&model, &opt, 15.5);
        let n = sh.n;
        let (y0, _t, u) = sh.unpack(&p.solved.z);
        let sys = model.system(u, 0.0).unwrap();
        let mut f0 = [0.0; MAX_STATES];
        sys.rhs(&y0, &p.solved.mode, crate::aero::Branch::AsWritten, &mut f0);
        let base = sh.flow_period(&p.solved.z, &p.solved.mode).unwrap();
        for eps in [1e-7, 1e-6, 1e-5, 1e-4] {
            let mut y = y0;
            for i in 0..n {
                y[i] += eps * f0[i];
            }
            let z = sh.pack(&y, sh.unpack(&p.solved.z).1, u);
            let e = sh.flow_period(&z, &p.solved.mode).unwrap();
            let mut worst = (0.0, 0);
            for i in 0..n {
                let d = ((e.y[i] - base.y[i]) / eps - f0[i]) / (f0[i].abs() + sh.scale[i] * 1.0);
                if d.abs() > worst.0 { worst = (d.abs(), i); }
            }
            println!("dt {dt:.1e} eps {eps:.0e}: worst rel defect {:.3e} at {} events {}", worst.0, worst.1, e.events);
        }
    }
}

#[test]
fn probe_events() {
    let mut case = Case::dos_santos_2017();
    case.aero.beddoes_leishman.d_alpha1_deg = 0.0;
    let model = Model::new(&case).unwrap();
    let mut opt = model.continuation_options(12.0, 20.0);
    opt.dt_s = 2.5e-4;
    let (sh, p) = settled_orbit(&model, &opt, 15.5);
    let n = sh.n;
    let (y0, _t, u) = sh.unpack(&p.solved.z);
    let sys = model.system(u, 0.0).unwrap();
    let mut f0 = [0.0; MAX_STATES];
    sys.rhs(&y0, &p.solved.mode, crate::aero::Branch::AsWritten, &mut f0);
    std::env::set_var("SF_EVENTS", "1");
    eprintln!("BASE");
    let _ = sh.flow_period(&p.solved.z, &p.solved.mode).unwrap();
    let eps = 1e-5;
    let mut y = y0;
    for i in 0..n {
        y[i] += eps * f0[i];
    }
    eprintln!("SHIFTED by {eps}");
    let z = sh.pack(&y, sh.unpack(&p.solved.z).1, u);
    let _ = sh.flow_period(&z, &p.solved.mode).unwrap();
    std::env::remove_var("SF_EVENTS");
}

#[test]
fn probe_fd_small_dt() {
    let mut case = Case::dos_santos_2017();
    case.aero.beddoes_leishman.d_alpha1_deg = 0.0;
    let model = Model::new(&case).unwrap();
    for dt in [1e-3, 5e-4, 2.5e-4, 1.25e-4] {
        let mut opt = model.continuation_options(12.0, 20.0);
        opt.dt_s = dt;
        let (mut sh, p) = settled_orbit(&model, &opt, 15.5);
        let n = sh.n;
        let z = p.solved.z.clone();
        let mode = p.solved.mode;
        let (r0, _) = sh.residual(&z, &mode).unwrap();
        let mut line = format!("dt {dt:.2e}:");
        for (central, step) in [(false, 1e-7), (true, 1e-5), (true, 1e-4), (true, 1e-3)] {
            sh.central = central;
            sh.fd_step = step;
            let j = sh.jacobian(&z, &mode, &r0).unwrap();
            let (m, t) = multipliers(&j, n);
            line += &format!(" [{central} {step:.0e}] {:.2e}", (m[t] - nalgebra::Complex::new(1.0, 0.0)).norm());
        }
        println!("{line}");
    }
}

#[test]
fn probe_kinks() {
    let model = paper();
    let opt = model.continuation_options(12.0, 20.0);
    let (sh, p) = settled_orbit(&model, &opt, 14.2);
    std::env::set_var("SF_KINKS", "1");
    let _ = sh.flow_period(&p.solved.z, &p.solved.mode).unwrap();
    std::env::remove_var("SF_KINKS");
}

#[test]
fn probe_split_mechanics() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../cases/lee-price-wong-1999.toml")).unwrap();
    for law in ["", "bilinear"] {
        let mut case = Case::from_toml_str(&text).unwrap();
        if law == "bilinear" {
            case.structure.plunge_spring = crate::structure::SpringLaw::Bilinear { breakpoint: 0.1, outer_ratio: 1.0 };
        }
        let model = Model::new(&case).unwrap();
        let opt = model.continuation_options(6.0, 8.0);
        let (_sh, p) = settled_orbit(&model, &opt, 7.0);
        println!("law {law:?}: trivial error {:.3e} max modulus {:.6}", p.trivial_error(), p.max_modulus());
    }
}

#[test]
fn probe_split_bl() {
    for law in ["", "bilinear"] {
        let mut case = Case::dos_santos_2017();
        if law == "bilinear" {
            case.structure.plunge_spring = crate::structure::SpringLaw::Bilinear { breakpoint: 0.1, outer_ratio: 1.0 };
        }
        let model = Model::new(&case).unwrap().with_aero(AeroKind::BlAttached);
        let opt = model.continuation_options(12.0, 20.0);
        let (_sh, p) = settled_orbit(&model, &opt, 14.2);
        println!("bl-attached law {law:?}: trivial error {:.3e} max modulus {:.6}", p.trivial_error(), p.max_modulus());
    }
}
