//! `stability --speeds` (V-g / V-f diagram) and the time-history figure of `simulate --out`.
use std::path::PathBuf;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stallflutter"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("stallflutter-vg-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

#[test]
fn stability_speeds_writes_csv_json_and_figure_and_agrees_with_flutter() {
    let dir = tmpdir("vg");
    let d = dir.to_str().unwrap();
    let text = ok(&run(&[
        "stability",
        "--speeds",
        "1:20:0.5",
        "--out",
        d,
        "--json",
    ]));
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("vg.json")).unwrap()).unwrap();
    assert_eq!(v, file);
    // The crossing is the flutter command's, to the last bit.
    let fl: serde_json::Value = serde_json::from_str(&ok(&run(&["flutter", "--json"]))).unwrap();
    assert_eq!(v["flutter"], fl["results"][0]);
    assert!(v["flutter_mode"].is_u64());
    // vg.csv: the documented columns, one row per airspeed and mode, no NaN.
    let csv = std::fs::read_to_string(dir.join("vg.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "speed_m_s,mode,frequency_hz,damping_ratio,real_per_s"
    );
    let n: usize = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["speed_m_s"].as_array().unwrap().len())
        .sum();
    assert_eq!(lines.count(), n);
    assert!(!csv.to_lowercase().contains("nan") && !csv.contains("inf"));
    for f in ["vg.png", "vg.svg"] {
        assert!(std::fs::metadata(dir.join(f)).unwrap().len() > 1000, "{f}");
    }
}

#[test]
fn bad_speed_ranges_exit_2_naming_speeds() {
    for s in ["5:1:1", "1:1:1", "0:5:1", "1:5:0", "1:5", "1:100000:0.001"] {
        let out = run(&["stability", "--speeds", s]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{s}: {err}");
        assert!(err.contains("--speeds"), "{s}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    // --speed and --speeds exclude each other; --out needs --speeds.
    assert_eq!(
        run(&["stability", "--speed", "5", "--speeds", "1:5:1"])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(
        run(&["stability", "--speed", "5", "--out", "x"])
            .status
            .code(),
        Some(2)
    );
}

#[test]
fn simulate_out_writes_the_time_history_figure() {
    let dir = tmpdir("hist");
    ok(&run(&[
        "simulate",
        "--speed",
        "15.5",
        "--duration",
        "3",
        "--out",
        dir.to_str().unwrap(),
    ]));
    for f in ["timeseries.png", "timeseries.svg"] {
        assert!(std::fs::metadata(dir.join(f)).unwrap().len() > 1000, "{f}");
    }
    let svg = std::fs::read_to_string(dir.join("timeseries.svg")).unwrap();
    for t in ["Pitch", "Plunge", "Lift coefficient", "Flow phase"] {
        assert!(svg.contains(t), "{t}");
    }
}
