//! CLI tests of the potential-flow models and the nondimensional cases (issue 4, part A).
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stallflutter"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn case(name: &str) -> String {
    format!("{}/../../cases/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

#[test]
fn flutter_with_theodorsen_and_wagner_on_the_hodges_pierce_case() {
    let hp = case("hodges-pierce-hp1");
    let t = json(&run(&["flutter", &hp, "--aero", "theodorsen", "--json"]));
    let v = t["results"][0]["reduced_velocity"].as_f64().unwrap();
    assert_eq!(t["results"][0]["aero"], "theodorsen");
    assert!((v - 2.1839).abs() < 2e-3 * 2.1839, "{v}");
    let w = json(&run(&["flutter", &hp, "--aero", "wagner", "--json"]));
    let v = w["results"][0]["reduced_velocity"].as_f64().unwrap();
    assert!((v - 2.1704).abs() < 2e-3 * 2.1704, "{v}");
}

#[test]
fn theodorsen_outside_flutter_is_a_user_error() {
    let hp = case("hodges-pierce-hp1");
    for args in [
        vec!["simulate", &hp, "--reduced-velocity", "2"],
        vec!["stability", &hp, "--reduced-velocity", "2"],
        vec![
            "sweep",
            &hp,
            "--reduced-velocities",
            "1:2:1",
            "--duration",
            "5",
        ],
    ] {
        let out = run(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("theodorsen") && err.contains("flutter"),
            "{err}"
        );
    }
}

#[test]
fn sweep_takes_reduced_velocities() {
    let lpw = case("lee-price-wong-1999");
    let v = json(&run(&[
        "sweep",
        &lpw,
        "--reduced-velocities",
        "5:7:1",
        "--branches",
        "fresh",
        "--duration",
        "200",
        "--json",
    ]));
    let pts = v["points"].as_array().unwrap();
    assert_eq!(v["aero"], "wagner");
    let speeds: Vec<f64> = pts
        .iter()
        .map(|p| p["speed_m_s"].as_f64().unwrap())
        .collect();
    // b w_alpha = 1 m/s in this case, so the airspeeds equal the reduced velocities.
    assert_eq!(speeds.len(), 3);
    for (u, want) in speeds.iter().zip([5.0, 6.0, 7.0]) {
        assert!((u - want).abs() < 1e-12, "{u}");
    }
    let out = run(&["sweep", &lpw, "--duration", "5"]);
    assert_eq!(out.status.code(), Some(2));
}
