//! `stallflutter pitching`: JSON contract, comparison with a shipped NASA TM-84245 frame, errors.
use std::path::PathBuf;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stallflutter"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON object")
}

/// The vendored NASA TM-84245 frames, `data/mcalister1982/` of the repository (`data/README.md`).
/// Panics (the test fails) when the folder or the frame the tests read is missing: the data are
/// part of the repository, a missing file is a broken checkout, not a reason to skip.
fn data_dir() -> PathBuf {
    let d = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../data/mcalister1982"
    ));
    assert!(
        d.join("frame_10208.csv").is_file(),
        "measured frames missing: {}/frame_10208.csv (vendored in the repository, see data/README.md)",
        d.display()
    );
    d
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stallflutter-pitch-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn pitching_json_has_the_documented_keys() {
    let v = json(&run(&[
        "pitching",
        "--mach",
        "0.3",
        "--k",
        "0.1",
        "--mean",
        "10",
        "--amplitude",
        "5",
        "--json",
    ]));
    for k in ["cl_max", "cl_min", "cm_min"] {
        assert!(v[k].as_f64().is_some_and(f64::is_finite), "{k}: {v}");
    }
    assert!(v["cycles"].as_u64().unwrap() >= 3);
    assert_eq!(v["converged"].as_bool(), Some(true));
    assert!(v.get("comparison").is_none());
    // U = M a with the shipped case's a = 340 m/s (to roundoff).
    assert!((v["speed_m_s"].as_f64().unwrap() - 0.3 * 340.0).abs() < 1e-9);
    assert!(v["cl_max"].as_f64().unwrap() > v["cl_min"].as_f64().unwrap());
}

/// `--cycles 1` is in the documented range [1, 10000]: one cycle has nothing to be compared
/// with, so it is reported as not converged with a `null` difference (exit 0), not refused.
#[test]
fn pitching_one_cycle_reports_a_null_difference() {
    let cycles = |n: &str| {
        let args = [
            "--mach",
            "0.3",
            "--k",
            "0.1",
            "--mean",
            "12",
            "--amplitude",
            "10",
        ];
        let mut all = vec!["pitching"];
        all.extend(args);
        all.extend(["--cycles", n, "--json"]);
        json(&run(&all))
    };
    let v = cycles("1");
    assert_eq!(v["cycles"].as_u64(), Some(1));
    assert_eq!(v["converged"].as_bool(), Some(false));
    assert!(v["cycle_difference"].is_null(), "{v}");
    assert!(v["cl_max"].as_f64().is_some_and(f64::is_finite), "{v}");
    let two = cycles("2");
    assert!(
        two["cycle_difference"].as_f64().is_some_and(|d| d > 0.0),
        "{two}"
    );
}

#[test]
fn pitching_compare_on_a_shipped_frame() {
    let d = data_dir();
    let frame = d.join("frame_10208.csv");
    let out_dir = tmpdir("cmp");
    let v = json(&run(&[
        "pitching",
        "--compare",
        frame.to_str().unwrap(),
        "--json",
        "--out",
        out_dir.to_str().unwrap(),
    ]));
    // Conditions taken from the file header.
    assert_eq!(v["mach"].as_f64(), Some(0.3));
    assert_eq!(v["reduced_frequency"].as_f64(), Some(0.099));
    assert_eq!(v["mean_deg"].as_f64(), Some(10.0));
    assert_eq!(v["amplitude_deg"].as_f64(), Some(4.9));
    let c = &v["comparison"];
    assert_eq!(c["cl_max_model"].as_f64(), v["cl_max"].as_f64());
    // cl_max_measured is the largest Cl of the file's cl_vs_alpha_deg series.
    let text = std::fs::read_to_string(&frame).unwrap();
    let max = text
        .lines()
        .filter_map(|l| l.strip_prefix("cl_vs_alpha_deg,"))
        .filter_map(|r| r.split(',').nth(1)?.parse::<f64>().ok())
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(c["cl_max_measured"].as_f64(), Some(max));
    // Validation bounds for this light-stall frame (docs/validation.md): the digitization is
    // +-0.02; we require RMS errors below 0.1 (Cl) and 0.03 (Cm) and the Cl peak within 0.05.
    let cl_rms = c["cl_rms_error"].as_f64().unwrap();
    let cm_rms = c["cm_rms_error"].as_f64().unwrap();
    assert!(cl_rms > 0.0 && cl_rms < 0.1, "{cl_rms}");
    assert!(cm_rms > 0.0 && cm_rms < 0.03, "{cm_rms}");
    assert!((c["cl_max_model"].as_f64().unwrap() - max).abs() < 0.05);
    for f in ["cycle.csv", "summary.json", "loops.svg", "loops.png"] {
        let m = std::fs::metadata(out_dir.join(f)).unwrap();
        assert!(m.len() > 100, "{f}");
    }
    let csv = std::fs::read_to_string(out_dir.join("cycle.csv")).unwrap();
    assert!(csv.starts_with("phase_deg,t_s,pitch_deg,alpha_deg,"));
    assert_eq!(
        csv.lines().count(),
        v["steps_per_cycle"].as_u64().unwrap() as usize + 2
    );
}

#[test]
fn pitching_user_errors_exit_2_and_name_the_field() {
    let d = tmpdir("bad");
    let bad = d.join("bad.csv");
    std::fs::write(&bad, "# mach=0.3\nseries,x,y\ncl_vs_alpha_deg,1.0,oops\n").unwrap();
    let o = run(&["pitching", "--compare", bad.to_str().unwrap(), "--json"]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("compare") && e.contains("line 3"), "{e}");

    let o = run(&[
        "pitching",
        "--compare",
        d.join("missing.csv").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));

    let o = run(&["pitching", "--k", "0.1", "--mean", "10", "--amplitude", "5"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--mach"));

    let o = run(&[
        "pitching",
        "--mach",
        "0.3",
        "--k",
        "-1",
        "--mean",
        "10",
        "--amplitude",
        "5",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--k"));
}
