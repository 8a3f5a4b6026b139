//! Help texts make sense for what each command does.
use std::process::Command;

fn help(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_stallflutter"))
        .args(args)
        .arg("--help")
        .output()
        .expect("binary runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8")
}

#[test]
fn identify_decay_is_wind_off_and_takes_no_airspeed() {
    let h = help(&["identify", "decay"]);
    assert!(h.contains("wind-off"), "{h}");
    for flag in ["--time", "--pitch", "--plunge", "--modes"] {
        assert!(
            h.contains(flag),
            "`identify decay --help` lacks {flag}:\n{h}"
        );
    }
    for flag in ["--speed-column", "--speed "] {
        assert!(
            !h.contains(flag),
            "`identify decay --help` lists {flag}:\n{h}"
        );
    }
    // The wind-on commands keep their airspeed options.
    for cmd in ["bifurcation", "spectra", "onset"] {
        let h = help(&["measured", cmd]);
        assert!(
            h.contains("--speed-column") && h.contains("--speed "),
            "{cmd}:\n{h}"
        );
    }
}
