//! UnsteadyAero BL variants against OpenFAST's own UA driver output (`data/openfast-ua`).

use stallflutter::ua_driver::{compare, run, DriverFile, OutFile};
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../data/openfast-ua")
        .join(name);
    assert!(
        p.exists(),
        "missing test data {} (copy of OpenFAST r-test, see data/openfast-ua/README.md)",
        p.display()
    );
    p
}

fn errors(dvr: &str, out: &str) -> Vec<(String, f64, f64)> {
    let d = DriverFile::from_file(&data(dvr)).unwrap();
    let r = run(&d).unwrap();
    let text = std::fs::read_to_string(data(out)).unwrap();
    let base = OutFile::parse(&text, out).unwrap();
    let c = compare(&r, &base).unwrap();
    for e in &c {
        println!(
            "{dvr}: {:>12} max |diff| = {:.3e} at t = {:.4}",
            e.channel, e.max_abs, e.at_time_s
        );
    }
    c.into_iter()
        .map(|e| (e.channel, e.max_abs, e.at_time_s))
        .collect()
}

const CHECKED: [&str; 11] = [
    "Cn", "Cc", "Cl", "Cd", "Cm", "Cn_pot", "Cn_prime", "fprime", "Cn_v", "Tau_V", "alpha_e",
];

fn check(dvr: &str, out: &str) {
    let e = errors(dvr, out);
    for name in CHECKED {
        let (_, m, t) = e
            .iter()
            .find(|x| x.0 == name)
            .cloned()
            .unwrap_or_else(|| panic!("channel {name} missing"));
        assert!(m <= 1e-3, "{dvr}: {name} differs by {m:.3e} at t = {t} s");
    }
}

#[test]
fn ua2_matches_openfast_baseline() {
    check("UA2.dvr", "UA2.out");
}

#[test]
fn deep_stall_ua2_matches_openfast_baseline() {
    check("deep_ua2.dvr", "deep_ua2.out");
}
