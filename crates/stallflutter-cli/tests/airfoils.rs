//! Command line: polars, the UnsteadyAero driver and the UA models in the aeroelastic commands.

use std::path::PathBuf;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stallflutter"))
        .args(args)
        .current_dir(root())
        .output()
        .unwrap()
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "stallflutter-airfoils-{name}-{}",
        std::process::id()
    ));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn ua_driver_reproduces_the_baseline_and_writes_openfasts_file() {
    assert!(
        root().join("data/openfast-ua/UA2.dvr").exists(),
        "missing data/openfast-ua"
    );
    let out = tmp("uad");
    let o = run(&[
        "ua-driver",
        "data/openfast-ua/UA2.dvr",
        "--out",
        out.to_str().unwrap(),
        "--compare",
        "data/openfast-ua/UA2.out",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let cmp = v["comparison"].as_array().unwrap();
    for c in cmp {
        if ["Cn", "Cc", "Cl", "Cd", "Cm"].contains(&c["channel"].as_str().unwrap()) {
            assert!(c["max_abs"].as_f64().unwrap() < 1e-3, "{c}");
        }
    }
    let text = std::fs::read_to_string(out.join("UA2.out")).unwrap();
    assert_eq!(text.lines().count(), 8 + 60);
    assert!(text.lines().nth(6).unwrap().contains("AB1N001Cn_prime"));
}

#[test]
fn discrete_ua_models_refuse_eigenvalue_commands_and_run_in_the_time_domain() {
    for cmd in [
        vec![
            "flutter",
            "cases/du21-section.toml",
            "--aero",
            "ua-bl-gonzalez",
        ],
        vec![
            "stability",
            "cases/du21-section.toml",
            "--aero",
            "ua-bl-minnema-pierce",
            "--speed",
            "10",
        ],
    ] {
        let o = run(&cmd);
        assert_eq!(o.status.code(), Some(2), "{cmd:?}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains("discrete-time") && e.contains("`bl`"), "{e}");
    }
    let o = run(&[
        "simulate",
        "cases/du21-section.toml",
        "--aero",
        "ua-bl-minnema-pierce",
        "--speed",
        "8",
        "--duration",
        "4",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["aero"], "ua-bl-minnema-pierce");
    // Below the flutter speed of `bl` on the same polar (12.9 m/s) the disturbance decays.
    assert_eq!(v["response"], "decaying", "{v}");
    // A UA model without a polar is a user error naming [aero.polar].
    let o = run(&["simulate", "--aero", "ua-bl-gonzalez", "--speed", "10"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("[aero.polar]"));
}

#[test]
fn polar_reports_the_fit_and_bad_files_name_the_line() {
    let out = tmp("polar");
    let o = run(&[
        "polar",
        "data/openfast-ua/DU21_A17.dat",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let a0 = v["fit"]["alpha0_deg"].as_f64().unwrap();
    assert!((a0 + 4.2).abs() < 0.3, "alpha0 {a0}");
    assert!(out.join("polar.png").exists() && out.join("polar.csv").exists());
    let bad = out.join("bad.csv");
    for (text, needle) in [
        (
            "alpha_deg,cl,cd,cm\n-180,0,0.1,0\n0,nan,0.01,0\n180,0,0.1,0\n",
            "line 3",
        ),
        (
            "alpha_deg,cl,cd,cm\n-180,0,0.1,0\n10,1,0.01,0\n5,0.5,0.01,0\n180,0,0.1,0\n",
            "line 4",
        ),
        (
            "alpha_deg,cl,cd,cm\n-90,0,0.1,0\n0,0,0.01,0\n180,0,0.1,0\n",
            "-180",
        ),
        ("alpha_deg,cl,cd,cm\n", "missing table"),
    ] {
        std::fs::write(&bad, text).unwrap();
        let o = run(&["polar", bad.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{text}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(needle), "{needle}: {e}");
    }
}
